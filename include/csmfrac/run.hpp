// Running a scene to an output directory (what `csmfrac run` does):
// step the world frame by frame, write the files of DESIGN.md §4 and the
// timing statistics. Shared by the CLI, the tests and the examples.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"

namespace csmfrac {

struct TimingStats {
  double mean = 0.0, p95 = 0.0, max = 0.0;
};
TimingStats timingStats(std::vector<double> samples);

// How sound the state is at the end of a run (summary.json "health").
struct RunHealth {
  double maxSpeed = 0.0;              // fastest valid vertex, m/s
  double speedLimit = 0.0;            // 3x the fastest handle speed plus what gravity explains by the end
  double worstEdgeStretch = 0.0;      // longest valid tet edge over its rest length
  double worstTetStretch = 0.0;       // largest principal stretch of any valid tet (sqrt of F^T F's largest eigenvalue)
  std::size_t surfaceEdges = 0;       // edges of the boundary surface
  std::size_t stretchedSurfaceEdges = 0;  // of them, longer than 3x their rest length
  std::size_t invertedTets = 0;       // valid tets with a signed volume <= 0 now
  std::size_t nonFinite = 0;          // vertices with a non-finite position or velocity
  std::size_t escapedVertices = 0;    // vertices where no load can put them (falling aside)
  // The first frame with a non-finite, escaped or too fast vertex, with
  // inverted tets holding over 0.1% of the volume, or with a tet edge over
  // 100x its rest length; 0: none.
  int unstableFrame = 0;
  std::string unstable;               // what happened then (the warning printed once)
};

struct RunSummary {
  std::string scene;
  std::string outputDir;
  int frames = 0;  // simulated: the scene's count, or fewer when interrupted
  bool interrupted = false;  // stopped early by interruptRequested() (SIGINT in the CLI)
  uint64_t steps = 0;
  std::size_t vertices = 0, tets = 0, clusters = 0;  // valid ones at the end
  std::size_t tetsInitial = 0;                       // valid tets as loaded
  std::size_t reorientedTets = 0;  // inverted input tets flipped when the mesh was built
  uint32_t pieces = 0;
  std::vector<double> pieceRestVolumes;  // largest first
  std::vector<PieceRecord> pieceHistory;  // every piece there has been, by stable id
  std::vector<PieceInfo> finalPieces;     // the pieces at the end, as rigid bodies
  uint64_t fractureEvents = 0;
  uint64_t compactions = 0;
  uint64_t contactIterations = 0;  // World::contactIterations()
  double restVolumeInitial = 0.0, restVolumeFinal = 0.0;
  double massInitial = 0.0, massFinal = 0.0;
  double maxSpeed = 0.0;  // largest vertex speed in the last frame
  TimingStats msPerFrame;
  double msPerFrameBeforeFirstFracture = 0.0;
  std::vector<std::pair<std::string, TimingStats>> stages;  // stage times per frame (substeps added up)
  std::vector<std::pair<std::string, TimingStats>> fractureParts;  // the fracture stage's parts, per frame
  uint64_t stateHash = 0;  // World::stateHash() at the end
  RunHealth health;
  std::vector<FractureEvent> events;
  int substeps = 1;
  BackendReport backend;  // where the sweeps ran, and the GPU's traffic
  int framesWritten = 0;
  double outputSeconds = 0.0;  // time spent writing files (not in msPerFrame)
};

struct RunOptions {
  std::string outDir;  // empty: the scene's output.dir
  bool writeFiles = true;  // false: simulate and measure only (benchmarks); nothing is written
  // Called after every frame with (frame index starting at 1, frame count).
  std::function<void(int, int)> onFrame;
  // Called once, the first time the run turns unstable (RunHealth::unstable).
  std::function<void(const std::string&)> onWarning;
  // Called with the world before the first frame (frame 0) and after every
  // frame, before onFrame (what `csmfrac render` draws). Its time counts as
  // output time, not in ms/frame.
  std::function<void(const World&, int frame)> onWorld;
};

// The world a scene describes: its mesh loaded (renumbered when
// mesh.reorder asks), built and validated, handle ids translated to the
// mesh's numbering (sceneWorldSettings). `report` gets what the build fixed;
// `inputSurface` the surface file the mesh was made from, if it was
// (loadSceneMesh), for the output's UVs (TexcoordSource, export.hpp).
World makeSceneWorld(const Scene& scene, BuildReport* report = nullptr, TriangleSurface* inputSurface = nullptr);

// What the scene's step will do to its fastest impacts, before the first
// step: one line for each object or moving collider that can reach an object
// or a box or sphere collider faster than that target is thick along the way
// in one step (its initial motion, and a fall onto what is below it), with
// the step that would not; empty when none can (docs/contact.md, "Fast
// impacts"). runScene reports them through RunOptions::onWarning.
std::vector<std::string> fastImpactWarnings(const Scene& scene, const World& world);

// Everything to warn of before the first step: an "auto" backend that runs
// on the CPU, and why (World::backendReport), then fastImpactWarnings. What
// run, render, view and Python's World.from_scene print.
std::vector<std::string> firstStepWarnings(const Scene& scene, const World& world);

// Builds the mesh and world first, so bad input fails before anything is
// written, and checks that the output folder can be made and written; an
// earlier run's results there are replaced when the first frame is done.
// Stops at a frame boundary once interruptRequested(), with the summary
// written and marked interrupted.
RunSummary runScene(const Scene& scene, const RunOptions& options = {});

// A state hash as summary.json and `csmfrac bench` print it (16 hex digits).
std::string stateHashText(uint64_t hash);

// The summary as written to summary.json.
std::string summaryJsonText(const RunSummary& summary);
// Fracture events and pieces as JSON arrays, exactly as summary.json's
// "events" and "final_pieces" hold them (the Python module hands them out
// so). `substeps` gives each event's frame.
std::string fractureEventsJsonText(std::span<const FractureEvent> events, int substeps);
std::string piecesJsonText(std::span<const PieceInfo> pieces);

}  // namespace csmfrac
