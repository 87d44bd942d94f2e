// Micro-benchmarks (Google Benchmark) of the hot paths: rotation
// extraction, one sweep of each kind over meshes from cube494 to 1M tets,
// one edge-split cut, one fracture event on a small and on a large mesh,
// and the sweeps on a TetGen mesh in TetGen's and in Morton order.
//
//   build/csmfrac_bench                               # everything
//   build/csmfrac_bench --benchmark_filter=Sweep      # a subset
//   build/csmfrac_bench --benchmark_out=bench.json --benchmark_out_format=json
//
// Counters: `members` (cluster-member slots per sweep) and `time_per_member`
// (seconds per member per sweep), the figure the CPU-speed targets are about.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/mat3.hpp"
#include "core/rotation_extraction.hpp"
#include "sim/clusters.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"
#include "csmfrac/world.hpp"
#include "fracture/plane_cut.hpp"
#include "sim/compliance.hpp"
#include "sim/shape_match.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {
namespace {

// ---- meshes -------------------------------------------------------------------------

// Grid boxes of about 10k, 100k and 1M tets (6 per cell), and cube494.
struct MeshSpec {
  const char* name;
  int cells;  // per axis; 0: data/cube494
};
constexpr MeshSpec kMeshes[] = {{"cube494", 0}, {"10k", 12}, {"100k", 26}, {"1M", 55}};

TetMesh loadMesh(int index) {
  const MeshSpec& m = kMeshes[index];
  if (m.cells == 0) {
    const std::string path = std::string(CSMFRAC_SOURCE_DIR) + "/data/cube494.node";
    return buildTetMesh(readTetGen(path), 1000.0);
  }
  return buildTetMesh(makeGridBox({0, 0, 0}, {1, 1, 1}, m.cells, m.cells, m.cells), 1000.0);
}

// A mesh with its clusters, built once per process and size.
struct Prepared {
  TetMesh mesh;
  ClusterSet clusters;
};
Prepared& prepared(int index, WeightMode mode) {
  static std::vector<std::unique_ptr<Prepared>> cache(2 * std::size(kMeshes));
  std::unique_ptr<Prepared>& slot = cache[2 * index + (mode == WeightMode::Mass ? 0 : 1)];
  if (!slot) {
    slot = std::make_unique<Prepared>();
    slot->mesh = loadMesh(index);
    Csr vertexTets = buildVertexTets(slot->mesh);
    slot->clusters = buildClusters(slot->mesh, buildOneRing(slot->mesh, vertexTets), mode);
  }
  return *slot;
}

// Positions stretched 10% along y and turned a little, so every cluster has
// real work to do in the first sweep and warm starts afterwards.
std::vector<Vec3f> deformed(const TetMesh& mesh) {
  std::vector<Vec3f> p(mesh.restPos);
  const float c = std::cos(0.1f), s = std::sin(0.1f);
  for (Vec3f& x : p) x = {c * x.x - s * x.y * 1.1f, s * x.x + c * x.y * 1.1f, x.z};
  return p;
}

void setMemberCounters(benchmark::State& state, const ClusterSet& cs) {
  state.counters["clusters"] = double(cs.validCount());
  state.counters["members"] = double(cs.memberCount());
  // Seconds per member slot per sweep (printed with its SI prefix, e.g. 9.2ns).
  state.counters["time_per_member"] = benchmark::Counter(
      double(cs.memberCount()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// ---- rotation extraction --------------------------------------------------------------

std::vector<Mat3f> randomMatrices(std::size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<Mat3f> out(n);
  for (Mat3f& m : out) m = {{g(rng), g(rng), g(rng)}, {g(rng), g(rng), g(rng)}, {g(rng), g(rng), g(rng)}};
  return out;
}

void BM_RotationCold(benchmark::State& state) {
  const std::vector<Mat3f> a = randomMatrices(1024, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    const Mat3f& m = a[i++ & 1023];
    Quatf q = coldStartRotation(m);
    benchmark::DoNotOptimize(extractRotation(m, q, 30));
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_RotationCold);

// Warm: the matrix is a rotation turned by a few milliradians from the
// start quaternion, as between two sweeps; 2 updates (the default).
void BM_RotationWarm(benchmark::State& state) {
  std::mt19937 rng(2);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<Mat3f> a(1024);
  std::vector<Quatf> start(1024);
  for (std::size_t k = 0; k < a.size(); ++k) {
    Vec3f axis = normalized(Vec3f{g(rng), g(rng), g(rng)});
    Quatf r = Quatf::fromAxisAngle(axis, 1.0f + 0.1f * g(rng));
    a[k] = r.toMatrix() * Mat3f::diagonal(1.1f, 0.95f, 1.0f);
    start[k] = (r * Quatf::fromAxisAngle(normalized(Vec3f{g(rng), g(rng), g(rng)}), 0.005f)).normalized();
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    Quatf q = start[k];
    benchmark::DoNotOptimize(extractRotation(a[k], q, int(state.range(0))));
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_RotationWarm)->Arg(1)->Arg(2);

// ---- sweeps -------------------------------------------------------------------------------

// Times `sweep(cs, p, pinned, params)` over the mesh's clusters: one
// untimed sweep first (cold starts, the colouring), then one per iteration.
template <typename Sweep>
void timeSweeps(benchmark::State& state, const TetMesh& mesh, const ClusterSet& clusters, int threads, Sweep sweep) {
  ClusterSet cs = clusters;
  std::vector<Vec3f> p = deformed(mesh);
  std::vector<uint8_t> pinned(p.size(), 0);
  SweepParams params;
  params.analyze = false;
  params.threads = threads;
  sweep(cs, p, pinned, params);
  for (auto _ : state) {
    sweep(cs, p, pinned, params);
    benchmark::ClobberMemory();
  }
  setMemberCounters(state, cs);
}

void BM_SweepGaussSeidel(benchmark::State& state) {
  Prepared& m = prepared(int(state.range(0)), WeightMode::Mass);
  state.SetLabel(kMeshes[state.range(0)].name);
  timeSweeps(state, m.mesh, m.clusters, 1, sweepGaussSeidel);
}
BENCHMARK(BM_SweepGaussSeidel)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The same sweep with the clusters' compliance (material.youngs_modulus, at
// 4 MPa): every member write also reads and writes its slot's correction L,
// and the rotations are extracted in one iteration of four (the others fit
// with the rotation held). Four iterations per timed call: divide by 4.
void BM_SweepGaussSeidelCompliant(benchmark::State& state) {
  Prepared& m = prepared(int(state.range(0)), WeightMode::Mass);
  state.SetLabel(kMeshes[state.range(0)].name);
  ClusterCompliance compliance;
  prepareCompliance(m.clusters, m.mesh.mass, {4e6, 1000.0, 1.0 / 60.0, 0.9}, compliance);
  timeSweeps(state, m.mesh, m.clusters, 1, [&](ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pin,
                                               SweepParams params) {
    useCompliance(params, compliance);
    params.iterations = kHeldRotationIterations;
    sweepGaussSeidel(cs, p, pin, params);
  });
}
BENCHMARK(BM_SweepGaussSeidelCompliant)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The stretch analysis every sweep ends a step with (analyzeClusters: one
// more fit of every cluster, and its eigen-analysis), against one iteration
// of the sweeps above.
void BM_StretchAnalysis(benchmark::State& state) {
  Prepared& m = prepared(int(state.range(0)), WeightMode::MassOverClusterCount);
  state.SetLabel(kMeshes[state.range(0)].name);
  ClusterSet cs = m.clusters;
  const std::vector<Vec3f> p = deformed(m.mesh);
  SweepParams params;
  analyzeClusters(cs, p, params);
  for (auto _ : state) {
    analyzeClusters(cs, p, params);
    benchmark::ClobberMemory();
  }
  setMemberCounters(state, cs);
}
BENCHMARK(BM_StretchAnalysis)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_SweepJacobi(benchmark::State& state) {
  Prepared& m = prepared(int(state.range(0)), WeightMode::MassOverClusterCount);
  state.SetLabel(std::string(kMeshes[state.range(0)].name) + ", " + std::to_string(state.range(1)) + " threads");
  JacobiScratch scratch;
  timeSweeps(state, m.mesh, m.clusters, int(state.range(1)), [&](auto&... a) { sweepJacobi(a..., scratch); });
}
BENCHMARK(BM_SweepJacobi)->ArgsProduct({{0, 1, 2, 3}, {1, 2}})->Unit(benchmark::kMillisecond);

void BM_SweepColoredGaussSeidel(benchmark::State& state) {
  Prepared& m = prepared(int(state.range(0)), WeightMode::Mass);
  state.SetLabel(std::string(kMeshes[state.range(0)].name) + ", " + std::to_string(state.range(1)) + " threads");
  ClusterColoring coloring;
  timeSweeps(state, m.mesh, m.clusters, int(state.range(1)),
             [&](auto&... a) { sweepColoredGaussSeidel(a..., coloring); });
}
BENCHMARK(BM_SweepColoredGaussSeidel)->ArgsProduct({{0, 1, 2, 3}, {1, 2}})->Unit(benchmark::kMillisecond);

// The same TetGen box of about 100k tets in TetGen's numbering (its Steiner
// points in insertion order) and renumbered along a Morton curve
// (mesh.reorder "morton"); one sweep of each kind, two threads where the
// sweep has them.
void BM_SweepVertexOrder(benchmark::State& state) {
  const bool morton = state.range(0) == 1;
  const int kind = int(state.range(1));  // 0 Gauss-Seidel, 1 Jacobi, 2 coloured Gauss-Seidel
  static std::unique_ptr<Prepared> cache[2][2];
  const WeightMode mode = kind == 1 ? WeightMode::MassOverClusterCount : WeightMode::Mass;
  std::unique_ptr<Prepared>& slot = cache[morton ? 1 : 0][kind == 1 ? 1 : 0];
  if (!slot) {
    RawTetMesh raw = makeTetGenBox({0, 0, 0}, {1, 1, 1}, "pq1.414a0.00002Q");
    if (morton) reorderMorton(raw);
    slot = std::make_unique<Prepared>();
    slot->mesh = buildTetMesh(raw, 1000.0);
    slot->clusters = buildClusters(slot->mesh, buildOneRing(slot->mesh, buildVertexTets(slot->mesh)), mode);
  }
  const char* kinds[] = {"gauss_seidel", "jacobi 2 threads", "gauss_seidel_colored 2 threads"};
  state.SetLabel(std::string(morton ? "morton, " : "tetgen order, ") + kinds[kind]);
  JacobiScratch scratch;
  ClusterColoring coloring;
  timeSweeps(state, slot->mesh, slot->clusters, kind == 0 ? 1 : 2, [&](auto&... a) {
    if (kind == 0) sweepGaussSeidel(a...);
    if (kind == 1) sweepJacobi(a..., scratch);
    if (kind == 2) sweepColoredGaussSeidel(a..., coloring);
  });
}
BENCHMARK(BM_SweepVertexOrder)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// ---- cutting and fracture -------------------------------------------------------------

// One plane cut (edge splits in every holder, crack faces) through the
// tets within 0.1 of the centre of a 10k-tet box, with the vertex->tet
// adjacency at hand as the world has it; the mesh is copied outside the
// timing for each cut (the copy has room to grow, as a world's arrays do).
void BM_EdgeSplitCut(benchmark::State& state) {
  const TetMesh base = loadMesh(1);
  std::vector<uint32_t> region;
  for (uint32_t t = 0; t < base.tetCount(); ++t) {
    Vec3f c{};
    for (uint32_t v : base.tets[t]) c += base.restPos[v] * 0.25f;
    if (norm(c - Vec3f{0.5f, 0.5f, 0.5f}) < 0.1f) region.push_back(t);
  }
  const Csr vertexTets = buildVertexTets(base);
  CutOptions options;
  options.vertexTets = &vertexTets;
  std::size_t splits = 0;
  for (auto _ : state) {
    state.PauseTiming();
    TetMesh mesh = base;
    mesh.tets.reserve(mesh.tetCount() * 2);
    for (auto* v : {&mesh.restPos, &mesh.pos, &mesh.vel}) v->reserve(v->size() * 2);
    mesh.mass.reserve(mesh.vertexCount() * 2);
    mesh.vertexValid.reserve(mesh.vertexCount() * 2);
    mesh.tetRestVolume.reserve(mesh.tetCount() * 2);
    mesh.tetValid.reserve(mesh.tetCount() * 2);
    mesh.faceTag.reserve(mesh.tetCount() * 2);
    state.ResumeTiming();
    CutResult cut = cutMesh(mesh, {{0.5, 0.51, 0.5}, normalized(Vec3d{0.2, 1.0, 0.1})}, region, options);
    splits = cut.splitEdges;
    benchmark::DoNotOptimize(cut);
  }
  state.counters["region_tets"] = double(region.size());
  state.counters["split_edges"] = double(splits);
}
BENCHMARK(BM_EdgeSplitCut)->Unit(benchmark::kMicrosecond);

// Fracture events: a world whose mesh starts stretched 2x along y breaks
// at every step; each iteration is one more step and its fracture stage is
// timed (manual timing). Appended storage grows geometrically, so now and
// then an event pays for moving an array; the mean over many events is
// the amortized cost. The first event (first growth of every array) is
// left out.
void BM_FractureEvent(benchmark::State& state) {
  const int index = int(state.range(0));
  const bool jacobi = state.range(1) != 0;
  state.SetLabel(std::string(kMeshes[index].name) + (jacobi ? ", Jacobi" : ", Gauss-Seidel"));
  const TetMesh base = loadMesh(index);
  WorldSettings settings;
  settings.material.iterations = 1;
  settings.solver.gravity = {0, 0, 0};
  settings.fracture.run = false;  // one cluster's cut: the cost of an event, not of a long crack
  settings.solver.sweep = jacobi ? SweepType::Jacobi : SweepType::GaussSeidel;
  uint64_t events = 0;
  double stageMs = 0.0;
  TetMesh mesh = base;
  for (Vec3f& x : mesh.pos) x.y *= 2.0f;
  World world(std::move(mesh), settings);
  world.step();
  for (auto _ : state) {
    const uint64_t before = world.fractureEvents();
    world.step();
    events += world.fractureEvents() - before;
    const double ms = world.lastProfile().stageMs[StepProfile::kFractureStage];
    stageMs += ms;
    state.SetIterationTime(ms * 1e-3);
  }
  state.counters["events_per_iteration"] = double(events) / double(state.iterations());
  // The time is per step; a step without an event (its best cluster was
  // refused, or cooling down) still costs the selection, so per event:
  state.counters["ms_per_event"] = events > 0 ? stageMs / double(events) : 0.0;
  state.counters["tets"] = double(base.validTetCount());
}
BENCHMARK(BM_FractureEvent)->Args({1, 0})->Args({1, 1})->UseManualTime()->Iterations(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FractureEvent)->Args({3, 0})->Args({3, 1})->UseManualTime()->Iterations(30)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace csmfrac

BENCHMARK_MAIN();
