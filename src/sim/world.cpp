// World step (thesis §4.1–4.3), read top to bottom:
//   handles   kinematic vertices move to their scripted place for t + dt;
//             force handles set this step's external accelerations
//   sweeps    shape matching: Gauss-Seidel or Jacobi over all clusters;
//             the last sweep stores each cluster's stretch analysis
//   integrate v += alpha (g - x) / dt + dt f / m ;  x += dt v   (eq. 4.16-4.17)
//   detect    clusters past the threshold and not cooling down -> candidates
//   fracture  selected candidates cut the mesh (src/fracture/fracture_stage.cpp)
// Each stage is timed into lastStageTimings().
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "csmfrac/error.hpp"
#include "csmfrac/world.hpp"
#include "sim/handles.hpp"
#include "sim/momentum_projection.hpp"
#include "sim/world_state.hpp"

namespace csmfrac {

namespace {

constexpr std::array<const char*, kStageCount> kStageNames = {"handles", "sweeps", "integrate", "detect", "fracture"};

class StageTimer {
 public:
  explicit StageTimer(StageTiming& slot) : m_slot(slot), m_start(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    m_slot.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_start).count();
  }

 private:
  StageTiming& m_slot;
  std::chrono::steady_clock::time_point m_start;
};

}  // namespace

WeightMode weightModeFor(SweepType sweep) {
  return sweep == SweepType::Jacobi ? WeightMode::MassOverClusterCount : WeightMode::Mass;
}

World::World(TetMesh mesh, WorldSettings settings) : m_state(std::make_unique<State>()) {
  State& s = *m_state;
  s.settings = std::move(settings);
  s.mesh = std::move(mesh);
  computeRestVolumesAndMasses(s.mesh, s.settings.material.density);
  if (s.mesh.validTetCount() == 0) throw Error(ErrorKind::Mesh, s.mesh.source + ": mesh has no valid tetrahedra");

  for (std::size_t v = 0; v < s.mesh.vertexCount(); ++v) {
    if (s.mesh.vertexValid[v] && !std::isnormal(s.mesh.mass[v]))
      throw Error(ErrorKind::Usage, s.mesh.source + ": density " + std::to_string(s.settings.material.density) +
                                        " gives vertex masses outside single-precision range");
  }
  s.vertexTets = buildVertexTets(s.mesh);
  s.deadTets = s.mesh.tetCount() - s.mesh.validTetCount();
  Csr oneRing = buildOneRing(s.mesh, s.vertexTets);
  s.clusters = buildClusters(s.mesh, oneRing, weightModeFor(s.settings.solver.sweep));
  // Dense points (thesis §7.2, §8): cutting a cut region again and again
  // makes ever smaller tets and clusters that destabilise the step. A
  // cluster under a quarter of the mesh's median cluster size still breaks,
  // but along the faces it has (see applyFracture) instead of adding vertices.
  std::vector<float> radii;
  for (uint32_t c = 0; c < s.clusters.size(); ++c) radii.push_back(clusterRadius(s.clusters, c));
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + long(radii.size() / 2), radii.end());
    s.minBreakRadius = 0.25f * radii[radii.size() / 2];
  }
  // Crumbs: no crack cuts off a piece under min_piece median tet volumes,
  // nor, on a mesh of a few tets, under 1% of the whole.
  std::vector<double> volumes;
  double totalVolume = 0.0;
  for (uint32_t t = 0; t < s.mesh.tetCount(); ++t)
    if (s.mesh.tetValid[t]) {
      volumes.push_back(s.mesh.tetRestVolume[t]);
      totalVolume += s.mesh.tetRestVolume[t];
    }
  if (!volumes.empty()) {
    std::nth_element(volumes.begin(), volumes.begin() + long(volumes.size() / 2), volumes.end());
    s.minPieceVolume = std::min(s.settings.fracture.minPiece * volumes[volumes.size() / 2], 0.01 * totalVolume);
  }
  if (s.clusters.validCount() == 0)
    throw Error(ErrorKind::Mesh, s.mesh.source + ": no cluster could be built (every 1-ring is flat or too small)");

  const std::size_t nv = s.mesh.vertexCount();
  s.pinned.assign(nv, 0);
  s.kinematicHandle.assign(nv, -1);
  s.externalAccel.assign(nv, Vec3f{});
  for (std::size_t h = 0; h < s.settings.handles.size(); ++h) {
    const HandleSpec& spec = s.settings.handles[h];
    std::string name = spec.name.empty() ? "handle" + std::to_string(h) : spec.name;
    s.handleVertices.push_back(selectVertices(s.mesh, spec.select, name));
    double m = 0.0;
    for (uint32_t v : s.handleVertices.back()) m += s.mesh.mass[v];
    s.handleMass.push_back(m);
    if (spec.type == HandleSpec::Type::Force) continue;
    // A later kinematic handle overrides an earlier one on shared vertices.
    for (uint32_t v : s.handleVertices.back()) {
      s.pinned[v] = 1;
      s.kinematicHandle[v] = int32_t(h);
    }
  }
  s.work = s.mesh.pos;
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::State::stageHandles(double tNext) {
  const float dt = float(settings.solver.dtSeconds);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    int32_t h = kinematicHandle[v];
    if (h < 0 || !mesh.vertexValid[v]) continue;
    const HandleSpec& spec = settings.handles[std::size_t(h)];
    Vec3f target = mesh.restPos[v];
    if (spec.type == HandleSpec::Type::Scripted) target += keyframeOffset(spec.keyframes, tNext).cast<float>();
    mesh.vel[v] = (target - mesh.pos[v]) / dt;
    mesh.pos[v] = target;
  }
  for (std::size_t i = 0; i < grabVertices.size(); ++i) {
    const uint32_t v = grabVertices[i];
    if (!mesh.vertexValid[v]) continue;
    mesh.vel[v] = (grabTargets[i] - mesh.pos[v]) / dt;
    mesh.pos[v] = grabTargets[i];
    pinned[v] = 1;
  }
  std::fill(externalAccel.begin(), externalAccel.end(), Vec3f{});
  for (std::size_t h = 0; h < settings.handles.size(); ++h) {
    const HandleSpec& spec = settings.handles[h];
    if (spec.type != HandleSpec::Type::Force) continue;
    if (!(time >= spec.startSeconds && time < spec.endSeconds) || handleMass[h] <= 0.0) continue;
    // The total force is spread by mass: every selected vertex gets F / M.
    Vec3f accel = (spec.force / handleMass[h]).cast<float>();
    for (uint32_t v : handleVertices[h]) externalAccel[v] += accel;
  }
}

void World::State::stageSweeps() {
  work = mesh.pos;
  SweepParams params;
  params.iterations = settings.material.iterations;
  params.warmRotationIterations = settings.solver.rotationIterations;
  params.coldRotationIterations = settings.solver.coldRotationIterations;
  params.threads = settings.solver.threads;
  switch (settings.solver.sweep) {
    case SweepType::GaussSeidel: sweepGaussSeidel(clusters, work, pinned, params); break;
    case SweepType::Jacobi: sweepJacobi(clusters, work, pinned, params, jacobi); break;
    case SweepType::ColoredGaussSeidel: sweepColoredGaussSeidel(clusters, work, pinned, params, coloring); break;
  }
}

void World::State::stageIntegrate() {
  const float dt = float(settings.solver.dtSeconds);
  const float alphaOverDt = float(settings.material.alpha) / dt;
  const Vec3f gravity = settings.solver.gravity.cast<float>();
  const float keep = float(std::max(0.0, 1.0 - settings.solver.damping * settings.solver.dtSeconds));
  refreshPieces();
  projectMomentum(mesh, vertexPiece, pieces, pinned, work, momentum);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (pinned[v] || !mesh.vertexValid[v]) continue;
    Vec3f vel = mesh.vel[v] + (work[v] - mesh.pos[v]) * alphaOverDt + (gravity + externalAccel[v]) * dt;
    vel *= keep;
    mesh.vel[v] = vel;
    mesh.pos[v] += vel * dt;
    if (!isFinite(mesh.pos[v]))
      throw Error(ErrorKind::Simulation, "simulation diverged at step " + std::to_string(steps) + ": vertex " +
                                        std::to_string(v) + " has a non-finite position (try a smaller dt)");
  }
}

void World::State::stageDetect() {
  candidates.clear();
  // Room for every cluster, so the list never grows inside a step (it only
  // reallocates here, and only after a cut added clusters).
  if (candidates.capacity() < clusters.size()) candidates.reserve(clusters.size() + clusters.size() / 2);
  const float threshold = float(settings.fracture.threshold);
  for (uint32_t c = 0; c < clusters.size(); ++c) {
    if (!clusters.valid[c]) continue;
    if (clusters.cooldown[c] > 0) {
      --clusters.cooldown[c];
      continue;
    }
    if (clusters.lambdaMax[c] > threshold)
      candidates.push_back({c, clusters.lambdaMax[c], clusters.crackNormalRest[c], clusters.restCentroid[c],
                            clusters.centroid[c]});
  }
  std::sort(candidates.begin(), candidates.end(), [](const FractureCandidate& a, const FractureCandidate& b) {
    return a.lambdaMax != b.lambdaMax ? a.lambdaMax > b.lambdaMax : a.cluster < b.cluster;
  });
}

void World::step() {
  State& s = *m_state;
  const double tNext = s.time + s.settings.solver.dtSeconds;
  {
    StageTimer timer(s.timings[kStageHandles]);
    s.stageHandles(tNext);
  }
  {
    StageTimer timer(s.timings[kStageSweeps]);
    s.stageSweeps();
  }
  {
    StageTimer timer(s.timings[kStageIntegrate]);
    s.stageIntegrate();
  }
  {
    StageTimer timer(s.timings[kStageDetect]);
    s.stageDetect();
  }
  {
    StageTimer timer(s.timings[kStageFracture]);
    s.stageFracture();
  }
  for (int i = 0; i < kStageCount; ++i) s.timings[i].name = kStageNames[i];
  s.time = tNext;
  ++s.steps;
}

const WorldSettings& World::settings() const { return m_state->settings; }
const TetMesh& World::mesh() const { return m_state->mesh; }
const ClusterSet& World::clusters() const { return m_state->clusters; }
std::span<const Vec3f> World::positions() const { return m_state->mesh.pos; }
std::span<const Vec3f> World::velocities() const { return m_state->mesh.vel; }
std::span<const Vec3f> World::restPositions() const { return m_state->mesh.restPos; }
double World::time() const { return m_state->time; }
uint64_t World::stepCount() const { return m_state->steps; }
const std::vector<FractureCandidate>& World::candidates() const { return m_state->candidates; }
uint64_t World::fractureEvents() const { return m_state->fractureLog.size(); }
const std::vector<FractureEvent>& World::fractureLog() const { return m_state->fractureLog; }
uint64_t World::compactions() const { return m_state->compactions; }
const std::vector<std::vector<uint32_t>>& World::handleVertices() const { return m_state->handleVertices; }

void World::grab(std::span<const uint32_t> vertices, std::span<const Vec3f> targets) {
  State& s = *m_state;
  if (vertices.size() != targets.size())
    throw Error(ErrorKind::Usage, "World::grab: " + std::to_string(vertices.size()) + " vertices but " +
                                      std::to_string(targets.size()) + " targets");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (vertices[i] >= s.mesh.vertexCount() || !s.mesh.vertexValid[vertices[i]])
      throw Error(ErrorKind::Usage, "World::grab: vertex " + std::to_string(vertices[i]) + " does not exist");
    if (!isFinite(targets[i]))
      throw Error(ErrorKind::Usage, "World::grab: the target of vertex " + std::to_string(vertices[i]) + " is not finite");
  }
  releaseGrab();
  s.grabVertices.assign(vertices.begin(), vertices.end());
  s.grabTargets.assign(targets.begin(), targets.end());
}

void World::releaseGrab() {
  State& s = *m_state;
  for (uint32_t v : s.grabVertices)
    if (v < s.pinned.size()) s.pinned[v] = s.kinematicHandle[v] >= 0 ? 1 : 0;
  s.grabVertices.clear();
  s.grabTargets.clear();
}

std::span<const uint32_t> World::grabbedVertices() const { return m_state->grabVertices; }

LiveSettings World::liveSettings() const {
  const WorldSettings& w = m_state->settings;
  return {w.material.alpha,     w.material.iterations, w.solver.sweep, w.solver.threads,
          w.fracture.enabled,   w.fracture.threshold,  w.fracture.mode};
}

void World::setLiveSettings(const LiveSettings& live) {
  auto refuse = [](const std::string& what) { throw Error(ErrorKind::Usage, "World::setLiveSettings: " + what); };
  if (!(live.alpha > 0.0 && live.alpha <= 1.0)) refuse("alpha " + std::to_string(live.alpha) + " is not in (0, 1]");
  if (live.iterations < 1 || live.iterations > 10000)
    refuse("iterations " + std::to_string(live.iterations) + " is not in [1, 10000]");
  if (live.threads < 1 || live.threads > 256) refuse("threads " + std::to_string(live.threads) + " is not in [1, 256]");
  if (!(live.threshold > 1.0) || !std::isfinite(live.threshold))
    refuse("threshold " + std::to_string(live.threshold) + " is not above 1");
  State& s = *m_state;
  const bool reweigh = weightModeFor(live.sweep) != weightModeFor(s.settings.solver.sweep);
  s.settings.material.alpha = live.alpha;
  s.settings.material.iterations = live.iterations;
  s.settings.solver.sweep = live.sweep;
  s.settings.solver.threads = live.threads;
  s.settings.fracture.enabled = live.fracture;
  s.settings.fracture.threshold = live.threshold;
  s.settings.fracture.mode = live.mode;
  if (reweigh) s.rebuildAllClusters();
}

void World::State::refreshPieces() const {
  if (!piecesDirty) return;
  std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
  vertexPiece.assign(mesh.vertexCount(), kNoPiece);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t])
      for (uint32_t v : mesh.tets[t]) vertexPiece[v] = tetPiece[t];
  piecesDirty = false;
}

const BoundarySurface& World::surface() const {
  if (m_state->surfaceDirty) {
    m_state->surface = extractBoundary(m_state->mesh);
    m_state->surfaceDirty = false;
  }
  return m_state->surface;
}

std::span<const uint32_t> World::vertexPieces() const {
  m_state->refreshPieces();
  return m_state->vertexPiece;
}

uint32_t World::pieceCount() const {
  m_state->refreshPieces();
  return m_state->pieces;
}

std::span<const char* const> World::stageNames() { return kStageNames; }

std::span<const StageTiming> World::lastStageTimings() const { return m_state->timings; }

}  // namespace csmfrac
