// The state behind csmfrac::World, split by owner (after Jolt's shared
// settings / motion properties and Box2D's step context):
//   SimState       what the sweeps and the integration read and write:
//                  mesh, adjacency, clusters, per-vertex data, piece
//                  labels, and the scratch that keeps a step allocation-free
//   FractureState  what selection and cutting keep between steps
//   StepContext    the constants of one step, built at its top
// Only the world folder sees both halves; sim/ and fracture/ see neither.
#pragma once

#include <array>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "csmfrac/world.hpp"
#include "fracture/topology_change.hpp"
#include "gpu/gpu.hpp"
#include "mesh/adjacency.hpp"
#include "sim/clusters.hpp"
#include "sim/colliders.hpp"
#include "sim/contact_impulses.hpp"
#include "sim/compliance.hpp"
#include "sim/deformation_damping.hpp"
#include "sim/momentum_projection.hpp"
#include "sim/piece_contact.hpp"
#include "sim/release_relaxation.hpp"
#include "sim/sweeps.hpp"
#include "sim/vertex_data.hpp"

namespace csmfrac {

// Compaction (and a rebuild of every cluster) runs when more than this
// share of the stored tets (clusters) is dead: its O(mesh) cost is then
// spread over many cuts, and the dead entries the sweeps skip never number
// more than a third of the live ones.
inline constexpr double kCompactDeadFraction = 0.25;

WeightMode weightModeFor(SweepType sweep);

// Per-step constants (Box2D's b2StepContext): built once in World::step and
// passed to the stages that read them, so no stage derives its own. No
// 1/dt: the handles divide by dt, and x * (1/dt) rounds differently from
// x / dt, so it would change every result.
struct StepContext {
  float dt = 0.0f;           // seconds
  float alphaOverDt = 0.0f;  // stiffness / dt (eq. 4.16)
  float damping = 0.0f;      // share of non-rigid velocity removed this step (material.damping)
  double t = 0.0;            // time at the start of the step
  double tNext = 0.0;        // t + dt: where kinematic handles must be at its end
  uint64_t step = 0;         // index of this step (0-based)
};

// The piece of every vertex (kInvalidIndex when in no valid tet), and the
// stable id of each piece. It changes only with the topology: labelled once
// when the world is built, split locally after a cut, and carried through a
// compaction's renumbering.
struct PieceLabels {
  std::vector<uint32_t> vertexPiece;
  uint32_t count = 0;
  std::vector<uint32_t> id;          // stable id of each piece number
  std::vector<PieceRecord> history;  // every piece there has been, by id
  void label(const TetMesh& mesh);   // the whole mesh; ids 0 .. count - 1
  void remap(const std::vector<uint32_t>& vertexMap, std::size_t vertexCount);
  // Piece `piece` broke into itself and the numbers from `before` on (what
  // splitPiecesAfterCut added): each part gets a new id naming the old one
  // as its parent. Returns the new ids; none when nothing was added.
  std::vector<uint32_t> renameParts(uint32_t piece, uint32_t before, uint64_t step, double seconds);
};

// Scratch of the contact stage (src/world/contact_stage.cpp).
struct ContactSolve {
  std::vector<Vec3f> before, predicted, work;  // velocities and positions as the stage found them; the solve's p
  std::vector<Vec3f> start;                    // where the step began (friction; a box's exit face)
  std::vector<uint8_t> mask;                   // what the solve's sweeps leave: pinned, or of a piece not in contact
  std::vector<uint32_t> members;               // free vertices of the pieces in contact
  std::vector<uint32_t> clusters;              // their clusters, in the Gauss-Seidel order
  std::vector<uint32_t> near;                  // members near a collider (the solve's push-out)
  std::vector<Vec3f> previous;                 // per member: where the solve's last iteration left it
  uint64_t iterations = 0;                     // the solve's iterations run, over the run (it stops once settled)
  std::vector<uint8_t> touching;               // per vertex: a collider put it back the step before
  uint64_t touchingVersion = 0;                // the topology `touching` was made on
  // Per vertex: the triangle it was paired with at the end of the last
  // step (RestingPairs; {kInvalidIndex, ...}: none), on topology restingVersion.
  std::vector<std::array<uint32_t, 3>> restingTriangle;
  uint64_t restingVersion = 0;
  std::vector<uint8_t> pieceTouched, pieceMoved;  // per piece: in contact; pushed by a moving collider
  std::vector<double> pieceRestitution;        // per piece: the bounce it gets (0 below kRestitutionSpeed)
  std::vector<double> lifted, came, leaves;    // per piece: energies (see the stage)
  ImpulseScratch impulses;
  PieceContactScratch pieces;  // contact between pieces
  float cell = 1.0f;           // its hash cell: twice the median rest edge of the loaded mesh
  float tolerance = 0.0f;      // depth inside another piece that is let be (a quarter of contact.thickness)
};

struct SimState {
  std::vector<double> clusterYoungs, clusterDensity;  // per cluster, with objects' own materials (ComplianceInputs)
  std::vector<double> tetDensity;                     // per tet, with objects' own densities (else empty)
  TetMesh mesh;
  Csr vertexTets;  // valid tets per vertex, kept current through cuts
  ClusterSet clusters;
  VertexData vertices;
  PieceLabels pieces;
  std::size_t deadTets = 0;  // invalid tets stored (counted as cuts kill them)
  // Scratch, kept between steps so a step allocates nothing.
  std::vector<Vec3f> work;  // working positions p of the sweeps
  JacobiScratch jacobi;
  ClusterCompliance compliance;  // material.youngs_modulus > 0
  // With compliance, the force handles' loads enter the solve: each loaded
  // vertex starts the sweeps shifted by dt^2 a / alpha (empty otherwise).
  std::vector<Vec3f> loadShift;
  ClusterColoring coloring;
  MomentumScratch momentum;
  DampingScratch damping;
  ReleaseScratch release;
  // Vertices the cuts of this step touched: the free vertices of their
  // pieces relax in position in the next step (fracture.recoil).
  std::vector<uint32_t> releaseSeeds;
  // Colliders (settings.colliders, prepared), where they are at the start
  // and the end of this step, their velocities over it, and what the
  // contact stage did.
  std::vector<ColliderShape> colliders;
  std::vector<Vec3d> colliderStart, colliderEnd, colliderVelocity;
  ContactStats contact;
  ContactSolve contactSolve;
  // solver.backend "vulkan" (or "auto" where a GPU opened): the Jacobi and
  // coloured sweeps on the GPU (src/gpu/); null on the CPU. `gpuFallback`:
  // why an "auto" backend runs on the CPU. `gpuOpenTried`: the GPU was
  // opened, or tried (an "auto" world tries once).
  std::unique_ptr<gpu::Sweeper> gpu;
  // With a GPU, the positions and velocities at the start of the step: a
  // GPU error in the sweeps puts them back, so that a failed step leaves
  // the world as it was (World::step).
  std::vector<Vec3f> stepStartPos, stepStartVel;
  std::string gpuFallback;
  bool gpuOpenTried = false;
  bool sweptOnGpu = false;  // the last step's sweeps ran on the GPU
  bool integratedOnGpu = false;  // and its momentum and integrate stages with them
};

struct FractureState {
  std::vector<FractureCandidate> candidates;  // this step's, largest stretch first
  // Thesis §4.3 step 6: centres of clusters ahead of a crack (of the last
  // cut, or with fracture.run=false of every cut), and the crack each
  // continues (its plane's index in crackPlanes); sorted by (vertex, plane).
  std::vector<uint32_t> priorityVertices;
  std::vector<uint32_t> priorityPlanes;
  std::vector<uint32_t> frontClusters;  // the step's clusters centred at priorityVertices (sorted; the GPU's wanted rows)
  std::vector<CutPlane> crackPlanes;          // planes cut so far, one per event
  std::vector<std::array<Vec3f, 2>> crackExtents;  // per plane: rest bounding box (min, max) of its cut's region
  std::vector<FractureEvent> log;
  std::function<void(const FractureEvent&)> listener;  // World::setFractureListener
  uint64_t listenerGeneration = 0;                     // counts setFractureListener calls
  float minBreakRadius = 0.0f;  // smaller clusters break along existing faces (dense points)
  double minPieceVolume = 0.0;  // no crack cuts off a piece of smaller rest volume
  uint64_t compactions = 0;
};

// Adds the time of its scope to a profile slot.
class ScopedTimer {
 public:
  explicit ScopedTimer(double& slotMs) : m_slot(slotMs), m_start(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    m_slot += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_start).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& m_slot;
  std::chrono::steady_clock::time_point m_start;
};

// A number as printf's %g writes it (in the World's error messages).
inline std::string formatGeneral(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

struct World::State {
  WorldSettings settings;
  SimState sim;
  FractureState fracture;
  double time = 0.0;
  uint64_t steps = 0;
  StepProfile profile;       // of the last step
  StepProfile frameProfile;  // of the last stepFrame
  BoundarySurface surface;  // cached for World::surface()
  bool surfaceCurrent = false;
  uint64_t topologyVersion = 0;  // World::topologyVersion()

  // The GPU sweeper of solver.backend (src/world/world_backend.cpp):
  // opened at the start where the settings allow, and whether this step's
  // sweeps run on it (which may open it, for "auto"; World::step asks once
  // a step, before the handles, and sets sim.sweptOnGpu).
  void setUpBackend();
  void openGpu();
  bool sweepsOnGpu();

  // Stages of a step (src/world/step.cpp), in order.
  void stageHandles(const StepContext& ctx);
  void applyLoadsToSolve();
  void stageSweeps(const StepContext& ctx);
  float lowestThreshold() const;  // the least stretch detection or a running crack acts on
  void syncAnalysis();            // the GPU's analysis, where it stayed there
  gpu::Integration gpuIntegration(const StepContext& ctx);
  void stageMomentum();
  void stageIntegrate(const StepContext& ctx);
  void stageContact(const StepContext& ctx);  // src/world/contact_stage.cpp
  bool findStepPairs(const StepContext& ctx, bool betweenPieces);
  void markContactPieces();
  void rememberRestingPairs(std::span<const PiecePair> pairs, bool afresh);
  void solveContactPositions();
  void capBounceEnergy();
  void stageDetect();
  void stageFracture(const StepContext& ctx);  // src/world/fracture_selection.cpp
  void pushOutAfterCuts(const StepContext& ctx);  // src/world/fracture_selection.cpp

  // Selection (src/world/fracture_selection.cpp).
  void selectThesis(const StepContext& ctx);
  void selectMulti(const StepContext& ctx);
  CutPlane crackPlaneFor(uint32_t c, const Vec3f& restNormal) const;
  // Whether `point` is within `margin` of crack `crack`'s extent (the box
  // of the region its cuts cut, FractureState::crackExtents).
  bool nearCrack(std::size_t crack, const Vec3d& point, double margin) const;
  Vec3f crackNormal(uint32_t c) const;
  float runThreshold(uint32_t c) const;  // 1 + run_fraction (cluster c's threshold - 1)
  std::vector<uint32_t> crackRun(uint32_t c, const CutPlane& plane) const;

  // One cut and everything it changes (src/world/fracture_apply.cpp).
  // Nothing: the plane cut nothing and the mesh is as it was. Stopped: its
  // crack opened nothing (no vertex copied) and was undone; the mesh is as
  // it was, the region cools down, no event is logged. Refined: edges were
  // split but nothing separated (every crack face would have cut off a
  // crumb, or none copied a vertex); cluster ids changed, no event is
  // logged. Cut: a crack opened, an event.
  enum class CutOutcome { Nothing, Stopped, Refined, Cut };
  struct CutReport {
    CutOutcome outcome = CutOutcome::Nothing;
    bool compacted = false;  // vertex ids changed (the change's compaction map)
  };
  CutReport applyFracture(const StepContext& ctx, uint32_t c, float lambdaMax, const CutPlane& plane,
                          FaceFallback fallback);
  void rebuildClustersAround(const TopologyChange& change, const std::vector<uint32_t>& regionVertices,
                             const RestQuat& brokenRotation);
  // Splits the piece labels after a cut; returns the piece's id before it
  // and the ids of its parts when it broke apart (FractureEvent).
  std::pair<uint32_t, std::vector<uint32_t>> updatePieces(const StepContext& ctx, const TopologyChange& change,
                                                          uint32_t centerVertex);
  void coolDownAt(const std::vector<uint32_t>& vertices);  // the clusters centred there wait cooldown_steps
  void markReleased(const std::vector<uint32_t>& touched);  // SimState::releaseSeeds, for the next step
  void updatePriorityList(const std::vector<uint32_t>& touched, const CutPlane& plane, float reach);
  void logEvent(const StepContext& ctx, const TopologyChange& change, uint32_t centerVertex, float lambdaMax,
                const CutPlane& plane, const std::vector<uint32_t>& touched,
                std::pair<uint32_t, std::vector<uint32_t>> pieces);
  void compactIfDue(TopologyChange& change);

  // Builds every cluster again (weights changed, or too many dead ones),
  // each keeping the state of its centre vertex's cluster.
  void rebuildAllClusters();
  // Drops invalid tets and vertices and renumbers everything that holds a
  // vertex index; returns the map.
  CompactionMap compact();
  void topologyChanged() {
    surfaceCurrent = false;
    ++topologyVersion;
  }

  // Motion writes (src/world/world_pieces.cpp): `vertex` if it is valid and
  // free, else a Usage error naming `what`; and a piece's free vertices set
  // to (or, keep = 1, given) a rigid motion about its centre of mass.
  // Colliders and the initial motion (src/world/world_colliders.cpp): the
  // colliders checked and prepared, the contact's sizes, the free vertices
  // set moving.
  void setUpColliders();
  const BoundarySurface& currentSurface();  // World::surface, brought up to date
  // Several objects (settings.objectMotions): throws Error(Usage) naming
  // the first vertex of one that starts inside another.
  void checkObjectsApart();
  void setInitialMotion();
  void setInitialMotion(const InitialMotion& motion, uint32_t firstVertex, uint32_t endVertex);
  uint32_t freeVertex(uint32_t vertex, const char* what) const;
  void setPieceMotion(uint32_t piece, const Vec3d& linear, const Vec3d& angular, double keep, const char* what);

  // Objects' own materials (src/world/object_materials.cpp; ObjectMaterial).
  bool objectMaterials() const;              // any object has one
  void checkObjectMaterials() const;         // throws Error(Usage) naming a value out of range
  void checkMasses() const;                  // throws Error(Mesh): no valid tet, or a mass out of float range
  const ObjectMaterial* objectOf(uint32_t vertex) const;  // null without objects
  void tetDensities(std::vector<double>& out) const;     // per tet; empty when all share material.density
  double clusterThreshold(uint32_t c) const;  // gamma of cluster c's object (inf: it does not break)
  // The world's; with objects' own moduli or densities, each cluster's in
  // sim.clusterYoungs and sim.clusterDensity (else those are emptied).
  ComplianceInputs complianceInputs();
};

}  // namespace csmfrac
