// The GPU backend's micro-benchmarks (csmfrac/gpu.hpp, benchGpuSweeps): one
// mesh, its clusters built as a world builds them, swept on the GPU with
// each sweep, beside the CPU's Jacobi sweep; a transfer-only step; the
// upload after a local rebuild of the clusters; a whole step with the
// integration on the GPU against one with it on the CPU; and, on request,
// each sweep's residual after 1 to 100 iterations.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "csmfrac/error.hpp"
#include "csmfrac/gpu.hpp"
#include "gpu/gpu.hpp"
#include "mesh/adjacency.hpp"
#include "sim/deformation_damping.hpp"
#include "sim/momentum_projection.hpp"
#include "sim/shape_match.hpp"

namespace csmfrac {

namespace {

struct Problem {
  std::vector<Vec3f> p;
  std::vector<uint8_t> pinned;
};

// Stretched 20% along x, twisted about x by 0.3 rad per unit of the
// mesh's size, shaken by 1% of it; held at the x-min face.
Problem stretchedStart(const TetMesh& mesh) {
  Vec3f lo = mesh.restPos.front(), hi = lo;
  for (const Vec3f& x : mesh.restPos) {
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  const float size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  std::mt19937 rng(91);
  std::normal_distribution<float> noise(0.0f, 0.01f * size);
  Problem pr;
  for (const Vec3f& x : mesh.restPos) {
    const Vec3f d = x - lo;
    const float a = 0.3f * d.x / size;
    pr.p.push_back(lo + Vec3f{1.2f * d.x, std::cos(a) * d.y - std::sin(a) * d.z, std::sin(a) * d.y + std::cos(a) * d.z} +
                   Vec3f{noise(rng), noise(rng), noise(rng)});
    pr.pinned.push_back(d.x < 1e-4f * size ? 1 : 0);
  }
  return pr;
}

template <typename F>
double medianMs(int repeats, F&& run) {
  std::vector<double> ms;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// The RMS distance of the members from their clusters' goals, every member
// slot counted once (the two sweeps' sets differ in weights only).
double residual(ClusterSet cs, const std::vector<Vec3f>& p) {
  double sum = 0.0, slots = 0.0;
  for (uint32_t c = 0; c < cs.size(); ++c) {
    if (!cs.valid[c]) continue;
    const ClusterFit fit = fitCluster(cs, c, p.data(), 2, 30);
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
      const Vec3f g = fit.rotation * cs.memberRestOffset[s] + fit.centroid;
      const Vec3f d = p[cs.memberVertex[s]] - g;
      sum += double(dot(d, d));
      slots += 1.0;
    }
  }
  return slots > 0.0 ? std::sqrt(sum / slots) : 0.0;
}

// The members of the valid cluster centred nearest the mesh's centre.
std::vector<uint32_t> membersOfACentralCluster(const ClusterSet& cs, const TetMesh& mesh) {
  Vec3f mean{};
  for (const Vec3f& x : mesh.restPos) mean += x;
  mean = mean / float(mesh.restPos.size());
  uint32_t best = 0;
  float nearest = INFINITY;
  for (uint32_t c = 0; c < cs.size(); ++c) {
    const float d = norm(mesh.restPos[cs.centerVertex[c]] - mean);
    if (cs.valid[c] && d < nearest) nearest = d, best = c;
  }
  std::vector<uint32_t> centers(cs.memberVertex.begin() + cs.offsets[best],
                                cs.memberVertex.begin() + cs.offsets[best + 1]);
  std::sort(centers.begin(), centers.end());
  centers.erase(std::unique(centers.begin(), centers.end()), centers.end());
  return centers;
}

// Steps from the stretched start, going on from each other (so that the GPU
// keeps its state, as in a run): one piece, the default damping, no
// gravity, at 60 Hz.
void benchIntegration(const TetMesh& mesh, const Problem& pr, const ClusterSet& set, const SweepParams& params,
                      int repeats, gpu::Sweeper& sweeper, GpuBench& out) {
  const float dt = 1.0f / 60.0f, share = dampingShare(10.0, dt);
  TetMesh state = mesh;
  state.pos = pr.p;
  state.vel.assign(mesh.vertexCount(), Vec3f{});
  const std::vector<Vec3f> noLoads(mesh.vertexCount(), Vec3f{});
  const std::vector<uint32_t> piece(mesh.vertexCount(), 0);
  gpu::Integration in;
  in.pos = &state.pos;
  in.vel = &state.vel;
  in.mass = &state.mass;
  in.accel = &noLoads;
  in.valid = &state.vertexValid;
  in.vertexPiece = &piece;
  in.pieceCount = 1;
  in.pieceVersion = 1;
  in.dt = dt;
  in.alphaOverDt = 1.0f / dt;
  in.damping = share;
  ClusterSet onGpu = set;
  std::vector<Vec3f> p;
  auto gpuStep = [&] {
    p = state.pos;
    sweeper.sweepJacobi(onGpu, p, pr.pinned, params, &in);
  };
  gpuStep();  // the first upload
  const gpu::Traffic before = sweeper.traffic();
  out.gpuStepMs = medianMs(repeats, gpuStep);
  const gpu::Traffic after = sweeper.traffic();
  const uint64_t steps = std::max<uint64_t>(1, after.steps - before.steps);
  out.stepUploadBytes = (after.uploadBytes - before.uploadBytes) / steps;
  out.stepDownloadBytes = (after.downloadBytes - before.downloadBytes) / steps;
  // The same steps with the sweeps on the GPU and the rest on the CPU.
  MomentumScratch momentum;
  DampingScratch damping;
  const std::vector<Vec3f> none;
  double cpuMs = 0.0;
  auto cpuStep = [&] {
    p = state.pos;
    sweeper.sweepJacobi(onGpu, p, pr.pinned, params);
    const auto start = std::chrono::steady_clock::now();
    projectMomentum(state, piece, 1, pr.pinned, none, p, momentum);
    for (std::size_t v = 0; v < p.size(); ++v)
      if (!pr.pinned[v]) state.vel[v] += (p[v] - state.pos[v]) * in.alphaOverDt;
    dampDeformation(onGpu, state.pos, state.mass, pr.pinned, dt, share, params.threads, state.vel, damping);
    for (std::size_t v = 0; v < p.size(); ++v)
      if (!pr.pinned[v]) state.pos[v] += state.vel[v] * dt;
    cpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> parts;
  out.gpuSweepCpuIntegrationMs = medianMs(repeats, [&] {
    cpuStep();
    parts.push_back(cpuMs);
  });
  std::sort(parts.begin(), parts.end());
  out.cpuIntegrationMs = parts[parts.size() / 2];
}

void benchConvergence(const TetMesh& mesh, const Csr& ring, const Problem& pr, gpu::Sweeper& sweeper,
                      GpuBench& out) {
  const ClusterSet jacobiSet = buildClusters(mesh, ring, WeightMode::MassOverClusterCount);
  const ClusterSet coloredSet = buildClusters(mesh, ring, WeightMode::Mass);
  for (int k : {1, 2, 5, 10, 20, 50, 100}) {
    GpuBenchConvergence row;
    row.iterations = k;
    SweepParams params;
    params.iterations = k;
    params.warmRotationIterations = 2;
    params.coldRotationIterations = 30;
    params.analyze = false;
    for (float rho : {0.0f, 0.999f}) {
      ClusterSet cs = jacobiSet;
      std::vector<Vec3f> p = pr.p;
      params.chebyshevRho = rho;
      sweeper.sweepJacobi(cs, p, pr.pinned, params);
      (rho > 0.0f ? row.chebyshev : row.jacobi) = residual(jacobiSet, p);
    }
    ClusterSet cs = coloredSet;
    ClusterColoring coloring;
    updateColoring(coloring, cs, pr.p.size());
    std::vector<Vec3f> p = pr.p;
    params.chebyshevRho = 0.0f;
    sweeper.sweepColored(cs, p, pr.pinned, params, coloring);
    row.colored = residual(coloredSet, p);
    out.convergence.push_back(row);
  }
}

}  // namespace

GpuBench benchGpuSweeps(const TetMesh& mesh, const GpuBenchOptions& o) {
  if (mesh.vertexCount() == 0) throw Error(ErrorKind::Usage, "benchGpuSweeps: the mesh has no vertex");
  std::unique_ptr<gpu::Sweeper> sweeper = gpu::makeSweeper(o.device);
  GpuBench out;
  out.device = sweeper->device().name;
  out.vertices = mesh.vertexCount();
  out.tets = mesh.tetCount();
  out.iterations = o.iterations;
  const Problem pr = stretchedStart(mesh);
  const Csr vertexTets = buildVertexTets(mesh);
  const Csr ring = buildOneRing(mesh, vertexTets);
  ClusterSet jacobiSet = buildClusters(mesh, ring, WeightMode::MassOverClusterCount);
  out.clusters = jacobiSet.size();
  out.memberSlots = jacobiSet.memberCount();
  SweepParams params;
  params.iterations = o.iterations;
  params.threads = o.cpuThreads;
  std::vector<Vec3f> p = pr.p;
  auto fresh = [&] { p = pr.p; };
  sweeper->sweepJacobi(jacobiSet, p, pr.pinned, params);  // the first upload and cold rotations
  out.gpuJacobiMs = medianMs(o.repeats, [&] { fresh(), sweeper->sweepJacobi(jacobiSet, p, pr.pinned, params); });
  {
    ClusterSet cpuSet = jacobiSet;
    JacobiScratch scratch;
    out.cpuJacobiMs = medianMs(o.repeats, [&] { fresh(), sweepJacobi(cpuSet, p, pr.pinned, params, scratch); });
  }
  // A step with no work: what crosses the bus each step.
  SweepParams none = params;
  none.iterations = 0;
  none.analyze = false;
  const gpu::Traffic before = sweeper->traffic();
  out.transferMs = medianMs(o.repeats, [&] { sweeper->sweepJacobi(jacobiSet, p, pr.pinned, none); });
  const gpu::Traffic after = sweeper->traffic();
  const uint64_t steps = std::max<uint64_t>(1, after.steps - before.steps);
  out.uploadBytesPerStep = (after.uploadBytes - before.uploadBytes) / steps;
  out.downloadBytesPerStep = (after.downloadBytes - before.downloadBytes) / steps;
  // The cluster part of a cut: one cluster's members get new clusters.
  const std::size_t clustersBefore = jacobiSet.size();
  rebuildClustersAt(jacobiSet, mesh, vertexTets, membersOfACentralCluster(jacobiSet, mesh),
                    WeightMode::MassOverClusterCount);
  out.cutClusters = jacobiSet.size() - clustersBefore;
  const gpu::Traffic beforeCut = sweeper->traffic();
  const double cutMs = medianMs(1, [&] { sweeper->sweepJacobi(jacobiSet, p, pr.pinned, none); });
  out.cutUploadBytes = sweeper->traffic().clusterBytes - beforeCut.clusterBytes;
  out.fullUploadBytes = sweeper->traffic().fullClusterBytes - beforeCut.fullClusterBytes;
  out.cutUploadMs = std::max(0.0, cutMs - out.transferMs);
  // The coloured sweep, on its own weights (as a world builds them).
  ClusterSet coloredSet = buildClusters(mesh, ring, WeightMode::Mass);
  ClusterColoring coloring;
  updateColoring(coloring, coloredSet, p.size());
  for (const std::vector<uint32_t>& g : coloring.groups) out.colors += g.empty() ? 0 : 1;
  out.overflow = coloring.overflow.size();
  fresh();
  sweeper->sweepColored(coloredSet, p, pr.pinned, params, coloring);
  out.gpuColoredMs =
      medianMs(o.repeats, [&] { fresh(), sweeper->sweepColored(coloredSet, p, pr.pinned, params, coloring); });
  benchIntegration(mesh, pr, jacobiSet, params, o.repeats, *sweeper, out);
  if (o.convergence) benchConvergence(mesh, ring, pr, *sweeper, out);
  return out;
}

}  // namespace csmfrac
