// The simulation world: a tet mesh, its clusters and handles, stepped in
// time. Settings are fixed at construction; the state changes each step.
// A step is an ordered list of timed stages (see stageNames()).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "csmfrac/clusters.hpp"
#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// A cluster whose largest principal stretch passed the threshold on the
// last sweep of the step and is not cooling down (thesis §4.3).
struct FractureCandidate {
  uint32_t cluster = 0;
  float lambdaMax = 0.0f;
  Vec3f restNormal{};    // crack normal, rest frame
  Vec3f restCentroid{};  // crack plane point, rest frame
  Vec3f centroid{};      // current centroid
};

// One cut of the mesh (thesis §4.3, §5): which cluster broke, along which
// rest-frame plane, and what it did to the mesh.
struct FractureEvent {
  uint64_t step = 0;  // step index (0-based) in which it happened
  double timeSeconds = 0.0;
  uint32_t centerVertex = 0;  // the broken cluster's centre vertex
  float lambdaMax = 0.0f;
  Vec3f restNormal{};
  Vec3f restPoint{};
  uint32_t tetsCut = 0;        // tets invalidated by the edge splits
  uint32_t tetsAdded = 0;
  uint32_t verticesAdded = 0;  // edge vertices and separation copies
  uint32_t crackFaces = 0;
  uint32_t snappedVertices = 0;  // vertices taken onto the plane instead of splitting near them
  // The plane cut nothing, so the crack followed existing faces nearest the
  // plane (a neighbourhood refined by earlier cracks).
  bool alongFaces = false;
};

// The settings that may change while a world runs (the viewer's controls).
struct LiveSettings {
  double alpha = 0.9;        // (0, 1]
  int iterations = 100;      // [1, 10000]
  SweepType sweep = SweepType::GaussSeidel;
  int threads = 1;           // [1, 256]
  bool fracture = true;
  double threshold = 1.5;    // > 1
  FractureMode mode = FractureMode::Thesis;
};

struct StageTiming {
  const char* name = "";
  double ms = 0.0;
};

class World {
 public:
  // Takes the mesh (masses are recomputed from `settings.material.density`).
  // Throws csmfrac::Error when a handle selects no vertex or names a vertex
  // that does not exist.
  World(TetMesh mesh, WorldSettings settings);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Advances one time step of settings().solver.dtSeconds.
  void step();

  const WorldSettings& settings() const;
  const TetMesh& mesh() const;
  const ClusterSet& clusters() const;
  std::span<const Vec3f> positions() const;
  std::span<const Vec3f> velocities() const;
  std::span<const Vec3f> restPositions() const;
  double time() const;
  uint64_t stepCount() const;

  // Boundary of the current mesh (cached until the topology changes).
  const BoundarySurface& surface() const;
  uint32_t pieceCount() const;
  // Piece of every vertex, in 0 .. pieceCount() - 1 (UINT32_MAX for a
  // vertex in no valid tet). Kept current through cuts without labelling
  // the whole mesh again; the numbering is not computePieces' numbering.
  std::span<const uint32_t> vertexPieces() const;

  // Candidates found by the last step, largest lambdaMax first.
  const std::vector<FractureCandidate>& candidates() const;
  // Fracture events applied so far, and their log.
  uint64_t fractureEvents() const;
  const std::vector<FractureEvent>& fractureLog() const;
  // Compactions of dead tets and vertices so far (vertex ids change then;
  // FractureEvent::centerVertex keeps the id it had at the time of its cut).
  uint64_t compactions() const;

  // Stages of a step, in order, and their times in the last step.
  static std::span<const char* const> stageNames();
  std::span<const StageTiming> lastStageTimings() const;

  // Vertices each handle selected, in handle order (for tools and tests).
  const std::vector<std::vector<uint32_t>>& handleVertices() const;

  // An interactive pull (the viewer's mouse): from the next step on, each
  // of `vertices` is held at its target (a kinematic handle, like a
  // scripted one), until releaseGrab. Throws csmfrac::Error (Usage) for a
  // vertex that does not exist or a target that is not finite. A cut that
  // copies a grabbed vertex leaves the copy free; a compaction renumbers
  // the grab with the mesh.
  void grab(std::span<const uint32_t> vertices, std::span<const Vec3f> targets);
  void releaseGrab();
  std::span<const uint32_t> grabbedVertices() const;

  LiveSettings liveSettings() const;
  // Takes effect from the next step. A sweep whose cluster weights differ
  // (Jacobi against the Gauss-Seidel kinds) rebuilds the clusters, keeping
  // their warm starts. Throws csmfrac::Error (Usage) naming a value out of range.
  void setLiveSettings(const LiveSettings& live);

 private:
  struct State;
  std::unique_ptr<State> m_state;
};

}  // namespace csmfrac
