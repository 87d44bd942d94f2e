// The three sweeps over all clusters (the "iterations" of thesis §4.2):
// Gauss-Seidel, Jacobi and coloured Gauss-Seidel. They share one kernel
// (shape_match.hpp) and differ only in order and threading.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/error.hpp"
#include "sim/clusters.hpp"

namespace csmfrac {

// Clusters per thread below which a parallel sweep starts no further thread:
// under these, a thread's share costs less than waking and joining it
// (Jacobi has two short phases per iteration, the coloured sweep a barrier
// per colour, so it needs more work per thread to pay).
inline constexpr int kJacobiClustersPerThread = 1024;
inline constexpr int kColoredClustersPerThread = 4096;

// Per cluster, column-major: the matrix M whose product with Apq the
// compliant fits take their rotation from (sim/compliance.hpp).
using RotationMetric = std::array<float, 9>;

// The compliant goals' per-slot data (sim/compliance.hpp, MemberGoals):
// qr = q - d and e = Aqq^-1 d; null: the thesis's goals R q + c.
struct ShapeOffsets {
  const Vec3f* rest = nullptr;
  const Vec3f* moment = nullptr;
};

struct SweepParams {
  int iterations = 1;
  // Caps on rotation updates per cluster fit: warm (from the cluster's last
  // rotation; the Newton-scaled update converges in two or three) and cold
  // (a cluster fitted for the first time).
  int warmRotationIterations = 2;
  int coldRotationIterations = 30;
  int threads = 1;
  // A thread is started only for this many clusters (0: the sweep's own
  // default, see each sweep); tests set 1 to split even a small mesh.
  int minClustersPerThread = 0;
  // Stretch analysis (thesis §4.3) on the sweeps' result (analyzeClusters).
  bool analyze = true;
  // Jacobi only: Chebyshev acceleration with this estimate of plain
  // Jacobi's spectral radius, in [0, 1); 0 is plain Jacobi.
  float chebyshevRho = 0.0f;
  // The clusters' compliance (sim/compliance.hpp): beta per cluster and the
  // per-slot corrections L, zero at the call. Null: every cluster moves its
  // members onto their goals (the thesis's rigid update).
  const float* beta = nullptr;
  Vec3f* lambda = nullptr;
  // With beta, all of these, set together by useCompliance
  // (sim/compliance.hpp); the sweeps refuse beta without them.
  ShapeOffsets shape;
  const RotationMetric* rotationMetric = nullptr;
  const float* shapeGain = nullptr;  // per member slot, 1 / h (Jacobi)
  const float* shapeStep = nullptr;  // per member slot, -1 / (h + beta) (Gauss-Seidel)
  // Changes whenever the arrays above are recomputed (ClusterCompliance::
  // version): the GPU sweeper uploads them only then.
  uint64_t complianceVersion = 0;
  // GPU only: which rows of the analysis (a cluster's lambdaMax, normal,
  // stretch, centroid) come back with a step. All of them with
  // fullAnalysis. Else the rows of wantedRows, and where some valid
  // cluster's lambdaMax passes analysisAbove (the GPU counts them), every
  // lambdaMax and the rows of those clusters and of the clusters centred at
  // their members: what fracture reads (docs/gpu.md, "One step"). The rest
  // stays on the GPU until Sweeper::fetchAnalysis asks for it, and where
  // none passed, the CPU's lambdaMax read min(1, analysisAbove) meanwhile.
  // analysisRows false: where some cluster passes, the whole analysis
  // instead of those rows (multi mode measures its candidates'
  // neighbourhoods again after each cut of the step).
  bool fullAnalysis = true;
  bool analysisRows = true;
  float analysisAbove = 0.0f;
  std::span<const uint32_t> wantedRows;  // sorted cluster ids
};

// Throws Error(Usage) for a compliant SweepParams (beta set) that lacks the
// rest of the compliance (useCompliance sets it all).
inline void checkCompliance(const SweepParams& params) {
  if (params.beta && !(params.lambda && params.shape.rest && params.shape.moment && params.shapeGain &&
                       params.shapeStep && params.rotationMetric))
    throw Error(ErrorKind::Usage, "SweepParams: beta without the rest of the compliance (set it with useCompliance)");
}

// Threads a parallel sweep starts for `work` clusters: params.threads, but
// one per params.minClustersPerThread (or `defaultPerThread`) at most, and
// at least one. The thread count never changes a sweep's result.
inline int sweepThreads(const SweepParams& params, int64_t work, int64_t defaultPerThread) {
  const int64_t perThread = params.minClustersPerThread > 0 ? params.minClustersPerThread : defaultPerThread;
  return int(std::max<int64_t>(1, std::min<int64_t>(std::max(1, params.threads), work / perThread)));
}

// The accelerated Jacobi sweep runs this many plain iterations first, while
// the rotations settle (Wang 2015 waits as long).
inline constexpr int kChebyshevDelay = 10;

// With a modulus, the accelerated Jacobi sweep (chebyshevRho above 0 and
// more than kChebyshevDelay iterations) accelerates a weighted Jacobi step:
// each cluster's correction of a vertex (sim/compliance.hpp) is this share
// of its full size, in every iteration. The rigid goals R q + c are
// (linearised) orthogonal projections, so the plain sweep that averages
// them has a spectrum in [0, 1], which the Chebyshev recurrence is made for. The compliant goals are not: they stiffen a cluster's thin
// directions up to kMaxShapeScale times and divide the step by the gain h.
// Beside a fresh crack, where clusters are small and turn fast, Chebyshev
// weights near 2 then drove the full step past itself: a crack edge a
// millimetre long ended stretched 10 times (docs/fracture-quality.md). The
// fixed point is the same; the plain sweeps (chebyshev_rho 0) and the rigid
// ones take full steps. (The rigid sweep under-relaxed as well: 36 -> 35
// of the 63 stress runs with Jacobi.)
inline constexpr float kJacobiRelaxation = 0.9f;

// Every valid cluster's stretch analysis (lambdaMax, crack normal, stretch
// tensor, centroid) on the working positions p, after the sweeps. A
// Gauss-Seidel sweep fits each cluster on a configuration that is no one's
// (the clusters before it in the order have moved its members, those after
// it not yet), which over-reads the stretch (1.30 in a bar strained 1.20)
// and tilts the crack normal; an accelerated Jacobi iteration moves its
// vertices past the configuration its fits read. The sweeps' result is the
// configuration the step goes on with. Costs one more fit per cluster per
// step. Every sweep calls it last.
void analyzeClusters(ClusterSet& cs, const std::vector<Vec3f>& p, const SweepParams& params);

// The same for the listed clusters only (in the list's order).
void analyzeClusterList(ClusterSet& cs, const std::vector<Vec3f>& p, const SweepParams& params,
                        std::span<const uint32_t> clusters);

// Gauss-Seidel style (thesis CPU, §4.2): clusters in index order, each reads
// the latest working positions and writes its goals back. `pinned[v]` != 0
// keeps vertex v where it is (fixed and scripted handles).
void sweepGaussSeidel(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                      const SweepParams& params);

// Gauss-Seidel over the listed clusters only, in the list's order (the
// contact solve: the clusters of the pieces in contact); analysis, when
// asked for, of those clusters only.
void sweepGaussSeidelClusters(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                              const SweepParams& params, std::span<const uint32_t> clusters);

// Jacobi (thesis §6.1, eq. 6.1): every cluster reads the same positions;
// every vertex then gathers its clusters' goals in slot order and averages
// them. No atomics, so results are bit-identical for any thread count.
// `scratch` holds every member slot's goal between the phases. With
// params.chebyshevRho > 0 each vertex moves past its mean goal, from the
// iterate before (see sweep_jacobi.cpp).
// omega of every iteration of an accelerated Jacobi sweep (1: a plain
// step): the Chebyshev recurrence on rho from iteration kChebyshevDelay on.
// The iterate before is defined from iteration 1 on, so the acceleration
// may start there at the earliest. The GPU sweep uses the same weights.
void chebyshevOmegas(float rho, int iterations, std::vector<float>& omega);

struct JacobiScratch {
  std::vector<Vec3f> goal;  // per member slot: R q + c of its cluster
  std::vector<Vec3f> next;
  std::vector<Vec3f> before;  // the iterate before the current one (accelerated only)
  std::vector<float> omega;   // per iteration: 1, or the Chebyshev weight
  // With compliance: the per-slot corrections L of the next iterate and of
  // the one before (params.lambda holds the current one at the start).
  std::vector<Vec3f> lambdaNext, lambdaBefore;
};
void sweepJacobi(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                 const SweepParams& params, JacobiScratch& scratch);

// Coloured Gauss-Seidel: clusters that share no vertex get the same colour;
// a sweep runs the colours in turn, and the clusters of one colour side by
// side (eight rotations at once, and split between threads): they touch
// disjoint vertices, so the result does not depend on how they are split.
// Sequential within a sweep like sweepGaussSeidel, but in colour order,
// so its results differ from it (not its convergence).
//
// The colouring follows the cluster set: clusters invalidated since the last
// sweep free their colour at their members, and appended ones take the
// lowest colour free at all of theirs (greedy, in cluster order), so a
// fracture event recolours only the clusters it rebuilt. A rebuilt set
// (another buildId) is coloured from scratch.
struct ClusterColoring {
  static constexpr int kColors = 64;  // colours with a bit per vertex; more go to `overflow`
  uint64_t buildId = 0;
  std::size_t colored = 0;             // clusters [0, colored) are placed
  std::size_t invalidSeen = 0;         // cs.invalidCount when they were
  std::vector<uint64_t> usedAt;        // per vertex: colours of the clusters holding it
  std::vector<std::vector<uint32_t>> groups;  // clusters of each colour, in cluster order
  std::vector<uint32_t> overflow;      // clusters with no colour free, run one by one
};
// Brings `coloring` up to date with `cs` (vertexCount: the mesh's vertices).
void updateColoring(ClusterColoring& coloring, const ClusterSet& cs, std::size_t vertexCount);
void sweepColoredGaussSeidel(ClusterSet& cs, std::vector<Vec3f>& p, const std::vector<uint8_t>& pinned,
                             const SweepParams& params, ClusterColoring& coloring);

}  // namespace csmfrac
