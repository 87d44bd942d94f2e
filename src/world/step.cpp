// One world step (thesis §4.1–4.3), read top to bottom:
//   handles    kinematic vertices (fixed, scripted, grabbed) move to where
//              they must be at t + dt; force handles whose window holds t
//              set this step's external accelerations (a force acts over
//              the step that starts inside its window)
//   sweeps     shape matching over all clusters (Gauss-Seidel, Jacobi or
//              coloured Gauss-Seidel; the last two on the GPU with
//              solver.backend "vulkan", and after them there the momentum
//              and integrate stages too, in the same submit, except in a
//              step that relaxes a cut or starts force loads in the
//              solve), rigid or, with a Young's modulus,
//              compliant (then force loads start in the solve); each
//              cluster's stretch analysis is stored by one more fit of
//              every cluster to the sweeps' result
//   momentum   piece labels brought up to date, then the net impulse and
//              torque of the sweeps' corrections removed from every free
//              piece (src/sim/momentum_projection.cpp)
//   integrate  v += alpha (g - x) / dt + dt f / m (eq. 4.16; f only where
//              the loads did not enter the solve), internal
//              damping of the non-rigid part of v, x += dt v (eq. 4.17);
//              in the step after a cut, the pieces it split take only
//              fracture.recoil of the pull into v and the rest into x
//   contact    vertices that ended the step inside a collider go back to
//              its surface, their approach velocity removed (restitution
//              and Coulomb friction: src/sim/colliders.hpp)
//   detect     clusters past the threshold and not cooling down become
//              candidates (reads only)
//   fracture   cooldowns tick, then selected candidates cut the mesh
//              (fracture_selection.cpp, fracture_apply.cpp)
// The constants of the step are built once (StepContext); each stage is
// timed into the profile.
#include <algorithm>
#include <array>
#include <cmath>

#include "csmfrac/error.hpp"
#include "sim/deformation_damping.hpp"
#include "sim/handles.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

constexpr std::array<const char*, StepProfile::kStageCount> kStageNames = {
    "handles", "sweeps", "momentum", "integrate", "contact", "detect", "fracture"};
constexpr std::array<const char*, StepProfile::kFracturePartCount> kFracturePartNames = {"select", "cut", "separate",
                                                                                         "rebuild", "compact"};
enum Stage : std::size_t { kHandles, kSweeps, kMomentum, kIntegrate, kContact, kDetect, kFracture };
static_assert(kFracture == StepProfile::kFractureStage);

}  // namespace

void World::State::stageHandles(const StepContext& ctx) {
  TetMesh& mesh = sim.mesh;
  VertexData& vd = sim.vertices;
  for (std::size_t h = 0; h < settings.handles.size(); ++h)
    vd.handlePose[h] = keyframePose(settings.handles[h].keyframes, ctx.tNext);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const int32_t h = vd.kinematicHandle[v];
    if (h < 0 || !mesh.vertexValid[v]) continue;
    const HandleSpec& spec = settings.handles[std::size_t(h)];
    Vec3f target = mesh.restPos[v];
    if (spec.type == HandleSpec::Type::Scripted)
      target = handleTarget(target, vd.handlePose[std::size_t(h)], spec.axis, vd.handlePivot[std::size_t(h)]);
    mesh.vel[v] = (target - mesh.pos[v]) / ctx.dt;
    mesh.pos[v] = target;
  }
  for (std::size_t i = 0; i < vd.grabVertices.size(); ++i) {
    const uint32_t v = vd.grabVertices[i];
    if (!mesh.vertexValid[v]) continue;
    mesh.vel[v] = (vd.grabTargets[i] - mesh.pos[v]) / ctx.dt;
    mesh.pos[v] = vd.grabTargets[i];
    vd.pinned[v] = 1;
  }
  std::fill(vd.externalAccel.begin(), vd.externalAccel.end(), Vec3f{});
  for (std::size_t h = 0; h < settings.handles.size(); ++h) {
    const HandleSpec& spec = settings.handles[h];
    if (spec.type != HandleSpec::Type::Force) continue;
    if (!(ctx.t >= spec.startSeconds && ctx.t < spec.endSeconds) || vd.handleMass[h] <= 0.0) continue;
    // The total force is spread by mass: every selected vertex gets F / M.
    const Vec3f accel = (spec.force / vd.handleMass[h]).cast<float>();
    for (uint32_t v : vd.handleVertices[h]) vd.externalAccel[v] += accel;
  }
}

// With compliance (material.youngs_modulus), the material has a stiffness
// of its own, so a force handle's load goes into the solve: its vertices
// start the sweeps shifted by dt^2 a / alpha, the sweeps spread the load
// through the material, and the update alpha (p - x) / dt gives them the
// impulse dt a. Without it (the thesis's rigid limit) the sweeps would
// absorb any load, so the load acts after them, v += dt a, as in the thesis.
void World::State::applyLoadsToSolve() {
  sim.loadShift.clear();
  if (!sim.compliance.enabled()) return;
  const VertexData& vd = sim.vertices;
  const float dt = float(settings.solver.dtSeconds);
  const float scale = dt * dt / float(settings.material.alpha);
  for (std::size_t v = 0; v < sim.mesh.vertexCount(); ++v) {
    const Vec3f a = vd.externalAccel[v];
    if (vd.pinned[v] || !sim.mesh.vertexValid[v] || (a.x == 0.0f && a.y == 0.0f && a.z == 0.0f)) continue;
    if (sim.loadShift.empty()) sim.loadShift.assign(sim.mesh.vertexCount(), Vec3f{});
    sim.loadShift[v] = a * scale;
    sim.work[v] += sim.loadShift[v];
  }
}

// The momentum and integrate stages' inputs, for the GPU to run them after
// its sweeps (gpu::Integration): the same as the CPU's below.
gpu::Integration World::State::gpuIntegration(const StepContext& ctx) {
  gpu::Integration in;
  in.pos = &sim.mesh.pos;
  in.vel = &sim.mesh.vel;
  in.mass = &sim.mesh.mass;
  in.accel = &sim.vertices.externalAccel;
  in.valid = &sim.mesh.vertexValid;
  in.vertexPiece = &sim.pieces.vertexPiece;
  in.pieceCount = sim.pieces.count;
  in.pieceVersion = topologyVersion + 1;  // the labels change only with the topology
  in.gravity = settings.solver.gravity.cast<float>();
  in.dt = ctx.dt;
  in.alphaOverDt = ctx.alphaOverDt;
  in.keep = float(std::max(0.0, 1.0 - settings.solver.damping * settings.solver.dtSeconds));
  in.damping = ctx.damping;
  return in;
}

void World::State::stageSweeps(const StepContext& ctx) {
  sim.work = sim.mesh.pos;
  const ComplianceInputs in = complianceInputs();
  prepareCompliance(sim.clusters, sim.mesh.mass, in, sim.compliance, sim.clusterYoungs, sim.clusterDensity);
  applyLoadsToSolve();
  SweepParams params;
  params.iterations = settings.material.iterations;
  params.warmRotationIterations = settings.solver.rotationIterations;
  params.coldRotationIterations = settings.solver.coldRotationIterations;
  params.threads = settings.solver.threads;
  // Below 1 in float too (at 1 the weight would stay at 2, undamped).
  params.chebyshevRho = float(std::clamp(settings.solver.chebyshevRho, 0.0, 0.99999));
  useCompliance(params, sim.compliance);
  // On the GPU, only the rows of the analysis this step may read come back
  // (SweepParams::fullAnalysis): those round a cluster past the lowest
  // threshold, and the crack front's clusters; the contact solve analyses
  // the pieces it touches itself. Multi mode measures its candidates'
  // neighbourhoods again after each cut of the step: all of it where a
  // cluster is past.
  params.fullAnalysis = false;
  params.analysisRows = settings.fracture.mode != FractureMode::Multi;
  std::vector<uint32_t>& front = fracture.frontClusters;
  front.clear();
  for (uint32_t v : fracture.priorityVertices) {
    const uint32_t k = v < sim.clusters.clusterOfVertex.size() ? sim.clusters.clusterOfVertex[v] : kInvalidIndex;
    if (k != kInvalidIndex) front.push_back(k);
  }
  std::sort(front.begin(), front.end());
  front.erase(std::unique(front.begin(), front.end()), front.end());
  params.wantedRows = front;
  params.analysisAbove = lowestThreshold();
  const std::vector<uint8_t>& pinned = sim.vertices.pinned;
  // On the GPU where the backend opened one: the Jacobi and coloured
  // sweeps, rigid or compliant (the sequential sweep, switched on live,
  // runs on the CPU; backendReport() says where the last step's ran).
  const bool gpu = sim.sweptOnGpu;  // World::step decided it (sweepsOnGpu)
  // The GPU integrates after its sweeps, but not a step that relaxes a
  // cut's release or has loads in the solve (their CPU code reads the
  // sweeps' result).
  sim.integratedOnGpu = gpu && sim.releaseSeeds.empty() && sim.loadShift.empty();
  const gpu::Integration then = sim.integratedOnGpu ? gpuIntegration(ctx) : gpu::Integration{};
  const gpu::Integration* integrate = sim.integratedOnGpu ? &then : nullptr;
  switch (settings.solver.sweep) {
    case SweepType::GaussSeidel: sweepGaussSeidel(sim.clusters, sim.work, pinned, params); break;
    case SweepType::Jacobi:
      if (gpu)
        sim.gpu->sweepJacobi(sim.clusters, sim.work, pinned, params, integrate);
      else
        sweepJacobi(sim.clusters, sim.work, pinned, params, sim.jacobi);
      break;
    case SweepType::ColoredGaussSeidel:
      if (gpu) {
        updateColoring(sim.coloring, sim.clusters, sim.work.size());
        sim.gpu->sweepColored(sim.clusters, sim.work, pinned, params, sim.coloring, integrate);
      } else {
        sweepColoredGaussSeidel(sim.clusters, sim.work, pinned, params, sim.coloring);
      }
      break;
  }
}

float World::State::lowestThreshold() const {
  double lowest = settings.fracture.threshold;
  for (const ObjectMotion& object : settings.objectMotions)
    if (object.material.breakable && object.material.threshold >= 0.0)
      lowest = std::min(lowest, object.material.threshold);
  return float(std::min(lowest, 1.0 + settings.fracture.runFraction * (lowest - 1.0)));
}

// Only after a step the GPU swept: a step on the CPU wrote its own analysis.
// Not inside a step: the step itself reads only the rows that came back.
void World::State::syncAnalysis() {
  if (sim.gpu && sim.sweptOnGpu && sim.gpu->analysisPending()) sim.gpu->fetchAnalysis(sim.clusters);
}

void World::State::stageMomentum() {
  if (sim.integratedOnGpu) return;  // done after the GPU's sweeps
  projectMomentum(sim.mesh, sim.pieces.vertexPiece, sim.pieces.count, sim.vertices.pinned, sim.loadShift, sim.work,
                  sim.momentum);
}

namespace {

// A vertex with a non-finite position ends the run (the step's integration
// made it, on the CPU or the GPU).
[[noreturn]] void diverged(uint64_t step, std::size_t v) {
  throw Error(ErrorKind::Simulation, "simulation diverged at step " + std::to_string(step) + ": vertex " +
                                         std::to_string(v) + " has a non-finite position (try a smaller dt)");
}

}  // namespace

void World::State::stageIntegrate(const StepContext& ctx) {
  TetMesh& mesh = sim.mesh;
  if (sim.integratedOnGpu) {  // the GPU's result, read back: checked as the CPU's loop below checks its own
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
      if (!sim.vertices.pinned[v] && mesh.vertexValid[v] && !isFinite(mesh.pos[v])) diverged(ctx.step, v);
    return;
  }
  const Vec3f gravity = settings.solver.gravity.cast<float>();
  const float keep = float(std::max(0.0, 1.0 - settings.solver.damping * settings.solver.dtSeconds));
  const float dt = ctx.dt;
  // In the step after a cut, a vertex of a piece it split keeps only
  // fracture.recoil of its released pull as speed, and moves by the rest
  // (src/sim/release_relaxation.hpp).
  const bool release = !sim.releaseSeeds.empty();
  std::vector<Vec3f>& shift = sim.release.shift;
  if (release)
    splitReleasedPull(mesh, sim.pieces.vertexPiece, sim.pieces.count, sim.vertices.pinned, sim.releaseSeeds,
                      sim.work, gravity, sim.vertices.externalAccel, !sim.loadShift.empty(), ctx.alphaOverDt, dt,
                      float(settings.fracture.recoil), sim.release);
  const float invDt = 1.0f / dt;
  // Loads in the solve are in work - pos already (applyLoadsToSolve).
  const bool loadsAfter = sim.loadShift.empty();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (sim.vertices.pinned[v] || !mesh.vertexValid[v]) continue;
    const Vec3f accel = loadsAfter ? gravity + sim.vertices.externalAccel[v] : gravity;
    mesh.vel[v] = mesh.vel[v] + (sim.work[v] - mesh.pos[v]) * ctx.alphaOverDt + accel * dt;
    if (release) mesh.vel[v] -= shift[v] * invDt;
  }
  // Internal damping acts on the new velocities at the positions they
  // start from, before the positions move.
  dampDeformation(sim.clusters, mesh.pos, mesh.mass, sim.vertices.pinned, dt, ctx.damping, settings.solver.threads,
                  mesh.vel, sim.damping);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (sim.vertices.pinned[v] || !mesh.vertexValid[v]) continue;
    mesh.vel[v] *= keep;
    mesh.pos[v] += mesh.vel[v] * dt;
    if (release) mesh.pos[v] += shift[v];
    if (!isFinite(mesh.pos[v])) diverged(ctx.step, v);
  }
  if (release) {
    restoreAngularMomentum(mesh, sim.pieces.vertexPiece, mesh.vel, sim.release);
    sim.releaseSeeds.clear();
  }
}

void World::State::stageDetect() {
  std::vector<FractureCandidate>& candidates = fracture.candidates;
  const ClusterSet& clusters = sim.clusters;
  candidates.clear();
  // Room for every cluster, so the list never grows inside a step (it only
  // reallocates here, and only after a cut added clusters).
  if (candidates.capacity() < clusters.size()) candidates.reserve(clusters.size() + clusters.size() / 2);
  const bool own = objectMaterials();
  const float threshold = float(settings.fracture.threshold);
  for (uint32_t c = 0; c < clusters.size(); ++c) {
    if (!clusters.valid[c] || clusters.cooldown[c] > 0) continue;
    if (clusters.lambdaMax[c] > (own ? float(clusterThreshold(c)) : threshold)) candidates.push_back({c});
  }
  for (FractureCandidate& k : candidates)
    k = {k.cluster, clusters.lambdaMax[k.cluster], crackNormal(k.cluster), clusters.restCentroid[k.cluster],
         clusters.centroid[k.cluster]};
  std::sort(candidates.begin(), candidates.end(), [](const FractureCandidate& a, const FractureCandidate& b) {
    return a.lambdaMax != b.lambdaMax ? a.lambdaMax > b.lambdaMax : a.cluster < b.cluster;
  });
}

void World::step() {
  State& s = *m_state;
  StepContext ctx;
  ctx.dt = float(s.settings.solver.dtSeconds);
  ctx.alphaOverDt = float(s.settings.material.alpha) / ctx.dt;
  ctx.damping = dampingShare(s.settings.material.damping, s.settings.solver.dtSeconds);
  ctx.t = s.time;
  ctx.tNext = s.time + s.settings.solver.dtSeconds;
  ctx.step = s.steps;
  StepProfile& profile = s.profile;
  profile = StepProfile{};
  // Where the sweeps run is decided once, before the handles (an "auto"
  // world may open its GPU here). The GPU can fail in the sweeps (a lost
  // device, no memory) after the handles moved their vertices, so a failed
  // step puts the positions and velocities back and leaves the world as it
  // was (the rest of what the two stages set is made afresh each step).
  const bool gpu = s.sweepsOnGpu();
  if (gpu) {
    s.sim.stepStartPos = s.sim.mesh.pos;
    s.sim.stepStartVel = s.sim.mesh.vel;
  }
  try {
    {
      ScopedTimer timer(profile.stageMs[kHandles]);
      s.stageHandles(ctx);
    }
    ScopedTimer timer(profile.stageMs[kSweeps]);
    s.stageSweeps(ctx);
  } catch (const Error& e) {
    if (gpu && e.kind() == ErrorKind::Gpu) {
      s.sim.mesh.pos = s.sim.stepStartPos;
      s.sim.mesh.vel = s.sim.stepStartVel;
    }
    throw;
  }
  {
    ScopedTimer timer(profile.stageMs[kMomentum]);
    s.stageMomentum();
  }
  {
    ScopedTimer timer(profile.stageMs[kIntegrate]);
    s.stageIntegrate(ctx);
  }
  {
    ScopedTimer timer(profile.stageMs[kContact]);
    s.stageContact(ctx);
  }
  {
    ScopedTimer timer(profile.stageMs[kDetect]);
    s.stageDetect();
  }
  const std::size_t loggedBefore = s.fracture.log.size();
  {
    ScopedTimer timer(profile.stageMs[kFracture]);
    s.stageFracture(ctx);
  }
  // Selection is what the fracture stage spent outside the other parts.
  double parts = 0.0;
  for (std::size_t i = StepProfile::kCut; i < StepProfile::kFracturePartCount; ++i) parts += profile.fractureMs[i];
  profile.fractureMs[StepProfile::kSelect] = std::max(0.0, profile.stageMs[kFracture] - parts);
  s.time = ctx.tNext;
  ++s.steps;
  // The step is whole when the listener hears of its events. A copy is
  // called, so that a listener may replace or remove itself; the one it
  // was replaced by hears from the next step on.
  if (s.fracture.listener && loggedBefore < s.fracture.log.size()) {
    const std::function<void(const FractureEvent&)> listener = s.fracture.listener;
    const uint64_t generation = s.fracture.listenerGeneration;
    for (std::size_t i = loggedBefore; i < s.fracture.log.size() && s.fracture.listenerGeneration == generation; ++i)
      listener(s.fracture.log[i]);
  }
}

void World::stepFrame() {
  StepProfile frame;
  for (int i = 0; i < m_state->settings.solver.substeps; ++i) {
    step();
    frame += m_state->profile;
  }
  m_state->frameProfile = frame;
}

StepProfile& StepProfile::operator+=(const StepProfile& other) {
  for (std::size_t i = 0; i < kStageCount; ++i) stageMs[i] += other.stageMs[i];
  for (std::size_t i = 0; i < kFracturePartCount; ++i) fractureMs[i] += other.fractureMs[i];
  return *this;
}

std::span<const char* const> World::stageNames() { return kStageNames; }
std::span<const char* const> World::fracturePartNames() { return kFracturePartNames; }
const StepProfile& World::lastProfile() const { return m_state->profile; }
const StepProfile& World::lastFrameProfile() const { return m_state->frameProfile; }

}  // namespace csmfrac
