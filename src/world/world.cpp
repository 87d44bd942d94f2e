// World: construction, what it shows, and what a user may change while it
// runs (grab, live settings). The step itself is in step.cpp, fracture in
// fracture_selection.cpp and fracture_apply.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "csmfrac/error.hpp"
#include "mesh/pieces.hpp"
#include "world/world_internal.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

// Dense points (thesis §7.2, §8): cutting a cut region again and again
// makes ever smaller tets and clusters that destabilise the step. A cluster
// under this share of the mesh's median cluster radius still breaks, but
// along the faces it has (widest snap) instead of adding vertices.
constexpr float kSmallClusterShare = 0.25f;
// On a mesh of a few tets min_piece median tets can be most of it: no crack
// cuts off a piece under this share of the whole either way.
constexpr double kCrumbShareOfWhole = 0.01;

template <typename T>
T median(std::vector<T> values) {
  std::nth_element(values.begin(), values.begin() + long(values.size() / 2), values.end());
  return values[values.size() / 2];
}

// The piece-size limits of FractureState, from the mesh as loaded.
void setBreakLimits(FractureState& fs, const SimState& sim, double minPiece) {
  std::vector<float> radii;
  for (uint32_t c = 0; c < sim.clusters.size(); ++c) radii.push_back(clusterRadius(sim.clusters, c));
  if (!radii.empty()) fs.minBreakRadius = kSmallClusterShare * median(radii);
  std::vector<double> volumes;
  double totalVolume = 0.0;
  for (uint32_t t = 0; t < sim.mesh.tetCount(); ++t)
    if (sim.mesh.tetValid[t]) {
      volumes.push_back(sim.mesh.tetRestVolume[t]);
      totalVolume += sim.mesh.tetRestVolume[t];
    }
  if (!volumes.empty()) fs.minPieceVolume = std::min(minPiece * median(volumes), kCrumbShareOfWhole * totalVolume);
}

}  // namespace

std::vector<uint32_t> selectHandleVertices(const TetMesh& mesh, const HandleSpec& handle) {
  return selectVertices(mesh, handle.select, handle.name);
}

WeightMode weightModeFor(SweepType sweep) {
  return sweep == SweepType::Jacobi ? WeightMode::MassOverClusterCount : WeightMode::Mass;
}

World::World(TetMesh mesh, WorldSettings settings) : m_state(std::make_unique<State>()) {
  State& s = *m_state;
  SimState& sim = s.sim;
  s.settings = std::move(settings);
  const double youngs = s.settings.material.youngsModulus;
  if (!(youngs == 0.0 || (youngs >= 1.0 && youngs <= 1e12)))  // NaN too; the scene reader says so first
    throw Error(ErrorKind::Usage, "material.youngs_modulus: " + formatGeneral(youngs) + " is not 0 or in [1, 1e12] Pa");
  sim.mesh = std::move(mesh);
  s.checkObjectMaterials();
  sim.vertices.setObjects(s.settings.objectMotions, sim.mesh.vertexCount());
  s.tetDensities(sim.tetDensity);
  computeRestVolumesAndMasses(sim.mesh, sim.tetDensity, s.settings.material.density);
  s.checkMasses();
  sim.vertexTets = buildVertexTets(sim.mesh);
  sim.deadTets = sim.mesh.tetCount() - sim.mesh.validTetCount();
  sim.clusters = buildClusters(sim.mesh, buildOneRing(sim.mesh, sim.vertexTets), weightModeFor(s.settings.solver.sweep));
  setBreakLimits(s.fracture, sim, s.settings.fracture.minPiece);
  if (sim.clusters.validCount() == 0)
    throw Error(ErrorKind::Mesh, sim.mesh.source + ": no cluster could be built (every 1-ring is flat or too small)");
  sim.vertices.init(sim.mesh, s.settings.handles);
  s.setUpBackend();
  s.setUpColliders();
  s.setInitialMotion();
  sim.work = sim.mesh.pos;
  sim.pieces.label(sim.mesh);
  s.checkObjectsApart();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const WorldSettings& World::settings() const { return m_state->settings; }
const TetMesh& World::mesh() const { return m_state->sim.mesh; }
// Where the analysis stayed on the GPU, it comes back first.
ClusterView World::clusters() const {
  m_state->syncAnalysis();
  return ClusterView(m_state->sim.clusters);
}
std::size_t World::validClusterCount() const { return m_state->sim.clusters.validCount(); }
const ClusterSet& clusterSetOf(const World& world) {
  world.m_state->syncAnalysis();
  return world.m_state->sim.clusters;
}
std::span<const Vec3f> World::positions() const { return m_state->sim.mesh.pos; }
std::span<const Vec3f> World::velocities() const { return m_state->sim.mesh.vel; }
std::span<const Vec3f> World::restPositions() const { return m_state->sim.mesh.restPos; }
double World::time() const { return m_state->time; }
uint64_t World::stepCount() const { return m_state->steps; }
const std::vector<FractureCandidate>& World::candidates() const { return m_state->fracture.candidates; }
uint64_t World::fractureEvents() const { return m_state->fracture.log.size(); }
const std::vector<FractureEvent>& World::fractureLog() const { return m_state->fracture.log; }
uint64_t World::compactions() const { return m_state->fracture.compactions; }
uint64_t World::contactIterations() const { return m_state->sim.contactSolve.iterations; }
uint64_t World::topologyVersion() const { return m_state->topologyVersion; }

void World::detachArrays(ArrayStorage& keep) {
  State& s = *m_state;
  TetMesh& mesh = s.sim.mesh;
  PieceLabels& pieces = s.sim.pieces;
  // The copies first: should one fail, nothing has changed. Then `keep`
  // takes the buffers the views read and the world the copies, by swaps,
  // which cannot fail.
  ArrayStorage copies{mesh.pos, mesh.vel, mesh.restPos, mesh.vertexValid, pieces.vertexPiece, pieces.id};
  keep = ArrayStorage{};
  auto detach = [](auto& own, auto& kept, auto& copy) noexcept {
    kept.swap(own);
    own.swap(copy);
  };
  detach(mesh.pos, keep.positions, copies.positions);
  detach(mesh.vel, keep.velocities, copies.velocities);
  detach(mesh.restPos, keep.restPositions, copies.restPositions);
  detach(mesh.vertexValid, keep.vertexValid, copies.vertexValid);
  detach(pieces.vertexPiece, keep.vertexPieces, copies.vertexPieces);
  detach(pieces.id, keep.pieceIds, copies.pieceIds);
}
const std::vector<std::vector<uint32_t>>& World::handleVertices() const { return m_state->sim.vertices.handleVertices; }

void World::grab(std::span<const uint32_t> vertices, std::span<const Vec3f> targets) {
  SimState& sim = m_state->sim;
  if (vertices.size() != targets.size())
    throw Error(ErrorKind::Usage, "World::grab: " + std::to_string(vertices.size()) + " vertices but " +
                                      std::to_string(targets.size()) + " targets");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (vertices[i] >= sim.mesh.vertexCount() || !sim.mesh.vertexValid[vertices[i]])
      throw Error(ErrorKind::Usage, "World::grab: vertex " + std::to_string(vertices[i]) + " does not exist");
    if (!isFinite(targets[i]))
      throw Error(ErrorKind::Usage, "World::grab: the target of vertex " + std::to_string(vertices[i]) + " is not finite");
  }
  sim.vertices.releaseGrab();
  sim.vertices.grabVertices.assign(vertices.begin(), vertices.end());
  sim.vertices.grabTargets.assign(targets.begin(), targets.end());
  // Held from now on, as releaseGrab frees them at once: pieces() and the
  // motion writes see the grab before the next step.
  for (uint32_t v : vertices) sim.vertices.pinned[v] = 1;
}

void World::releaseGrab() { m_state->sim.vertices.releaseGrab(); }

std::span<const uint32_t> World::grabbedVertices() const { return m_state->sim.vertices.grabVertices; }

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

// The new set keeps the old one's state, its analysis included: the rows
// still on the GPU follow through ClusterSet::analysisRow, so nothing is
// fetched here (a GPU error cannot leave the live settings half applied).
void World::State::rebuildAllClusters() {
  sim.clusters = rebuildKeepingState(sim.clusters, sim.mesh, sim.vertexTets, weightModeFor(settings.solver.sweep));
}

void PieceLabels::label(const TetMesh& mesh) {
  labelVertexPieces(mesh, vertexPiece, count);
  id.resize(count);
  history.clear();
  for (uint32_t p = 0; p < count; ++p) {
    id[p] = p;
    history.push_back(PieceRecord{p});
  }
}

void PieceLabels::remap(const std::vector<uint32_t>& vertexMap, std::size_t vertexCount) {
  // A compaction drops only vertices in no valid tet: every piece keeps its
  // number, and each kept vertex its label.
  std::vector<uint32_t> moved(vertexCount, kInvalidIndex);
  for (std::size_t v = 0; v < vertexMap.size() && v < vertexPiece.size(); ++v)
    if (vertexMap[v] != kInvalidIndex) moved[vertexMap[v]] = vertexPiece[v];
  vertexPiece = std::move(moved);
}

std::vector<uint32_t> PieceLabels::renameParts(uint32_t piece, uint32_t before, uint64_t step, double seconds) {
  if (count == before) return {};
  const uint32_t parent = id[piece];
  history[parent].brokenStep = int64_t(step);
  id.resize(count);
  std::vector<uint32_t> parts{piece};
  for (uint32_t p = before; p < count; ++p) parts.push_back(p);
  std::vector<uint32_t> ids;
  for (uint32_t p : parts) {
    const uint32_t child = uint32_t(history.size());
    id[p] = child;
    history.push_back(PieceRecord{child, parent, int64_t(step), -1, seconds});
    ids.push_back(child);
  }
  return ids;
}

const BoundarySurface& World::surface() const { return m_state->currentSurface(); }

const BoundarySurface& World::State::currentSurface() {
  if (!surfaceCurrent) {
    surface = extractBoundary(sim.mesh);
    for (std::size_t i = 0; i < surface.triangles.size(); ++i)
      surface.piece[i] = sim.pieces.id[sim.pieces.vertexPiece[surface.triangles[i][0]]];
    surfaceCurrent = true;
  }
  return surface;
}

std::span<const uint32_t> World::vertexPieces() const { return m_state->sim.pieces.vertexPiece; }
uint32_t World::pieceCount() const { return m_state->sim.pieces.count; }
std::span<const uint32_t> World::pieceIds() const { return m_state->sim.pieces.id; }
std::span<const PieceRecord> World::pieceHistory() const { return m_state->sim.pieces.history; }

uint32_t World::pieceNumber(uint32_t id) const {
  const std::vector<uint32_t>& ids = m_state->sim.pieces.id;
  const auto it = std::find(ids.begin(), ids.end(), id);
  return it == ids.end() ? kInvalidIndex : uint32_t(it - ids.begin());
}

std::vector<uint32_t> World::tetPieceIds() const {
  const SimState& sim = m_state->sim;
  std::vector<uint32_t> out(sim.mesh.tetCount(), kInvalidIndex);
  for (std::size_t t = 0; t < out.size(); ++t)
    if (sim.mesh.tetValid[t]) out[t] = sim.pieces.id[sim.pieces.vertexPiece[sim.mesh.tets[t][0]]];
  return out;
}

void World::setFractureListener(std::function<void(const FractureEvent&)> listener) {
  m_state->fracture.listener = std::move(listener);
  ++m_state->fracture.listenerGeneration;
}

uint64_t World::stateHash() const {
  const TetMesh& mesh = m_state->sim.mesh;
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  auto add = [&h](const void* data, std::size_t bytes) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  add(mesh.restPos.data(), mesh.restPos.size() * sizeof(Vec3f));
  add(mesh.pos.data(), mesh.pos.size() * sizeof(Vec3f));
  add(mesh.vel.data(), mesh.vel.size() * sizeof(Vec3f));
  add(mesh.vertexValid.data(), mesh.vertexValid.size());
  add(mesh.tets.data(), mesh.tets.size() * sizeof(Tet));
  add(mesh.tetValid.data(), mesh.tetValid.size());
  add(mesh.mass.data(), mesh.mass.size() * sizeof(float));
  // What the next steps start from besides the mesh: the clusters' warm
  // starts and cooldowns, the pins (handles and grab), the time, the
  // crack front the next cut continues, and the pieces the next step
  // relaxes (fracture.recoil).
  const ClusterSet& cs = m_state->sim.clusters;
  add(cs.valid.data(), cs.valid.size());
  add(cs.rotation.data(), cs.rotation.size() * sizeof(RestQuat));
  add(cs.rotationWarm.data(), cs.rotationWarm.size());
  add(cs.cooldown.data(), cs.cooldown.size() * sizeof(int32_t));
  add(m_state->sim.vertices.pinned.data(), m_state->sim.vertices.pinned.size());
  add(&m_state->time, sizeof(double));
  const FractureState& fs = m_state->fracture;
  add(fs.priorityVertices.data(), fs.priorityVertices.size() * sizeof(uint32_t));
  add(fs.priorityPlanes.data(), fs.priorityPlanes.size() * sizeof(uint32_t));
  add(m_state->sim.releaseSeeds.data(), m_state->sim.releaseSeeds.size() * sizeof(uint32_t));
  for (const CutPlane& p : fs.crackPlanes) {
    add(&p.point, sizeof(Vec3d));
    add(&p.normal, sizeof(Vec3d));
  }
  return h;
}

std::size_t ClusterView::size() const { return m_set->size(); }
std::size_t ClusterView::validCount() const { return m_set->validCount(); }
bool ClusterView::valid(uint32_t c) const { return m_set->valid[c] != 0; }
uint32_t ClusterView::centerVertex(uint32_t c) const { return m_set->centerVertex[c]; }
std::span<const uint32_t> ClusterView::members(uint32_t c) const {
  return {m_set->memberVertex.data() + m_set->offsets[c], m_set->memberVertex.data() + m_set->offsets[c + 1]};
}
Vec3f ClusterView::centroid(uint32_t c) const { return m_set->centroid[c]; }
float ClusterView::lambdaMax(uint32_t c) const { return m_set->lambdaMax[c]; }
int ClusterView::cooldown(uint32_t c) const { return m_set->cooldown[c]; }

}  // namespace csmfrac
