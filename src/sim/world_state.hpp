// The mutable state behind csmfrac::World, shared by the world's stage
// files (src/sim/world.cpp and src/fracture/fracture_stage.cpp).
#pragma once

#include <array>
#include <vector>

#include "csmfrac/world.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "sim/momentum_projection.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

inline constexpr double kCompactDeadFraction = 0.25;

enum Stage { kStageHandles, kStageSweeps, kStageIntegrate, kStageDetect, kStageFracture, kStageCount };

WeightMode weightModeFor(SweepType sweep);

// Largest rest distance of a member from the cluster's rest centroid.
float clusterRadius(const ClusterSet& cs, uint32_t c);
// Share of stored clusters that are invalid (replaced after cuts).
double deadClusterFraction(const ClusterSet& cs);

struct World::State {
  WorldSettings settings;
  TetMesh mesh;
  Csr vertexTets;                        // valid tets per vertex, current
  ClusterSet clusters;
  std::vector<Vec3f> work;               // working positions p of the sweeps
  std::vector<uint8_t> pinned;           // held by a fixed or scripted handle
  std::vector<int32_t> kinematicHandle;  // handle index per vertex, -1 if free
  std::vector<Vec3f> externalAccel;      // from force handles, this step
  std::vector<std::vector<uint32_t>> handleVertices;
  std::vector<uint32_t> grabVertices;    // World::grab: held at grabTargets
  std::vector<Vec3f> grabTargets;
  std::vector<double> handleMass;
  JacobiScratch jacobi;
  ClusterColoring coloring;  // the coloured Gauss-Seidel sweep's
  MomentumScratch momentum;
  double time = 0.0;
  uint64_t steps = 0;
  std::vector<FractureCandidate> candidates;
  uint64_t compactions = 0;
  std::size_t deadTets = 0;  // invalid tets stored (the mesh's, counted as cuts kill them)
  float minBreakRadius = 0.0f;             // smaller clusters break along existing faces (dense points)
  double minPieceVolume = 0.0;             // a crack cuts off no piece smaller than this (rest volume)
  std::vector<FractureEvent> fractureLog;
  std::vector<uint32_t> priorityVertices;  // thesis §4.3 step 6: centres of clusters ahead of the last crack
  std::vector<CutPlane> crackPlanes;       // planes cut so far; the last one is continued by priority clusters
  std::array<StageTiming, kStageCount> timings{};
  mutable BoundarySurface surface;
  mutable uint32_t pieces = 0;
  mutable bool surfaceDirty = true;
  // Piece of every vertex (kNoPiece when in no valid tet); changes only
  // with the topology, so it is kept, not recomputed every step.
  mutable std::vector<uint32_t> vertexPiece;
  mutable bool piecesDirty = true;
  void refreshPieces() const;

  void stageHandles(double tNext);
  void stageSweeps();
  void stageIntegrate();
  void stageDetect();
  void stageFracture();
  // Cuts the region of cluster c along `plane`; false when it cut nothing.
  // Nothing: the plane cut nothing and the mesh is as it was. Refined: edges
  // were split but every crack face would have cut off a crumb, so nothing
  // separated; cluster ids changed, no event is logged. Cut: an event.
  enum class CutOutcome { Nothing, Refined, Cut };
  CutOutcome applyFracture(uint32_t c, float lambdaMax, const CutPlane& plane, bool alongFaces);
  // The cluster's own crack plane, or an earlier crack's plane when that one
  // passes through the cluster in nearly the same direction.
  CutPlane crackPlaneFor(uint32_t c, const Vec3f& restNormal) const;
  // Builds every cluster again from the current mesh, warm starts and
  // cooldowns following their centre vertex: when local rebuilds have left
  // more than kCompactDeadFraction of the stored clusters invalid.
  void rebuildAllClusters();
  // Keep vertexTets current, row by row, through a cut's edge splits and
  // through the separation that follows (no pass over every tet).
  void updateAdjacencyAfterSplits(const CutResult& cut);
  void updateAdjacencyAfterSeparation(const SeparationResult& sep);
  // The clusters a crack from cluster c on `plane` runs through at once: c,
  // and every cluster reached through members that is past the threshold,
  // not cooling down, stretched along the plane's normal and centred within
  // its radius of the plane.
  std::vector<uint32_t> crackRun(uint32_t c, const CutPlane& plane) const;
  // Drops invalid tets and vertices and remaps everything that holds a
  // vertex index; runs when more than kCompactDeadFraction of the stored
  // tets are invalid, so its O(mesh) cost is spread over many cuts.
  void compact();
};

}  // namespace csmfrac
