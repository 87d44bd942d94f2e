// The clusters' compliance (material.youngs_modulus): shape matching with a
// Young's modulus, solved XPBD-style inside the sweeps (Macklin, Müller and
// Chentanez 2016, "XPBD: position-based simulation of compliant constrained
// dynamics", applied to a cluster's goals).
//
// The energy of cluster c. With A_c = sum w_i q_i q_i^T (w_i the member's
// weight in the fit: its vertex mass m_i for the Gauss-Seidel sweeps, m_i
// over its cluster count for Jacobi), F = Apq A_c^-1 the fitted
// deformation, M_c = tr(A_c) / 3 A_c^-1 (its eigenvalues held to at most
// kMaxShapeScale) and R the rotation that minimises the second term,
//   U_c = k_c / 2 [ sum w_i |x_i - c - F q_i|^2 + tr((F - R) A_c M_c (F - R)^T) ],
//   k_c = 3 E V_c / tr(A_c):
// the shape-matching penalty on what is not affine, plus, for the affine
// part, since A_c M_c = tr(A_c) / 3 I, E V_c / 2 |F - R|^2: the energy of
// the cluster's volume under a uniform strain in a material of Young's
// modulus E with no Poisson effect, the same in every direction whatever
// the cluster's shape. Along a nearly flat direction (a spread under a
// third of the mean) M_c is held and that direction weighs less (F is
// measured poorly along it). V_c is the cluster's share of the volume: each
// member gives its vertex's volume m_i / density divided by the number of
// clusters that hold it, so the shares add up to the body's volume.
//
// Why not the thesis's goals R q + c alone (U = k / 2 sum w |x - R q - c|^2,
// the first version of this model): under a small strain e their energy is
// k / 2 e : (e A_c), a material's only where A_c is isotropic. A cluster
// thin along n (one layer of a face, an edge) is soft along n, by
// A_nn / (tr(A_c) / 3), and the strain gathers there: on the coarse TetGen
// bar the clusters on the held face read 1.475 where the bar reads 1.34,
// and the bar tore at its grips.
//
// The goals that give U_c the gradient k_c w_i (x_i - g_i):
//   g_i = c + F q_i - (F - R) M_c q_i = c + R (q_i - d_i) + F d_i,
// d_i = q_i - M_c q_i (sim/shape_match.hpp, MemberGoals), with R the
// rotation of F A_c M_c = Apq M_c (rotationSource; F's own where M_c is not
// held); an isotropic A_c gives d = 0 and the thesis's goals and rotation.
//
// In one step, each fit of cluster c moves its free members by
//   dx_i = -(x_i - g_i + b_i L_i) / (h_i + b_i),  L_i += dx_i,
// with b_i = beta_c m_i / w_i, beta_c = alpha / (k_c dt^2), and L_i the
// correction c has given member i so far this step (XPBD's multiplier over
// the mass). h_i = max(1, 1 - w_i q_i^T A_c^-1 d_i) is how far the goal
// moves away as the member moves (the centroid's and the rotation's share
// left out, as the thesis's update leaves them out): above 1 where M_c
// stiffens a thin direction, and a step of 1 there would overshoot. The
// sweeps converge to the implicit step of those springs, whatever their
// order or count: a member ends -b_i L_i from its goal.
// alpha: the update takes alpha (p - x) / dt into the velocity (thesis eq.
// 4.16), so a spring of alpha k would carry the loads; beta_c = alpha /
// (k_c dt^2) makes it k_c for any alpha. beta_c = 0 is the thesis's update
// (x_i = g_i, a rigid limit that the iteration count approaches more or
// less closely).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mat3.hpp"
#include "sim/clusters.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

struct ClusterCompliance {
  std::vector<float> beta;      // per cluster: alpha / (k_c dt^2); empty: every cluster rigid
  std::vector<Vec3f> shapeRest;    // per member slot: q_i - d_i, d_i = q_i - M_c q_i
  std::vector<Vec3f> shapeMoment;  // per member slot: Aqq^-1 d_i (MemberGoals)
  std::vector<RotationMetric> metric;  // per cluster: M_c (the fits' rotation is Apq M_c's)
  std::vector<float> gain;         // per member slot: 1 / h_i
  std::vector<float> step;         // per member slot: -1 / (h_i + beta_c), the Gauss-Seidel sweeps' dx per residual
  std::vector<Vec3f> lambda;    // per member slot: L_i, zeroed at every step's start
  std::vector<uint32_t> count;  // per vertex: valid clusters holding it (scratch)
  // What beta was computed for: rebuilt when clusters or masses change.
  // `version` changes at every rebuild (unique in a process), so that a GPU
  // sweeper uploads the arrays only then.
  uint64_t version = 0;
  uint64_t buildId = 0;
  std::size_t clusters = 0, invalid = 0, vertices = 0;
  double youngs = 0.0, density = 0.0, dt = 0.0, alpha = 0.0;
  bool enabled() const { return !beta.empty(); }
};

// The most M_c (above) may stiffen a thin direction of a cluster: up to
// the mean spread tr(A_c) / 3 when its own spread is at least a third of
// that.
inline constexpr double kMaxShapeScale = 3.0;

// The most beta may be: a modulus so small (below 1 Pa, which the scene
// reader refuses) that it would be infinite in float is held here.
inline constexpr float kMaxBeta = 1e30f;

struct ComplianceInputs {
  double youngs = 0.0;   // Pa; 0: the thesis's rigid update
  double density = 0.0;  // kg/m^3
  double dt = 0.0;       // s
  double alpha = 1.0;    // material.alpha
};

// beta and the shape offsets of every valid cluster of `cs` from the vertex
// masses `mass`; recomputed only when the clusters, the masses or the inputs changed.
// youngs = 0 empties it. Also zeroes lambda (sized to the member slots)
// for the step about to run.
// `clusterYoungs` and `clusterDensity`, when objects have their own
// materials (else empty): each cluster's modulus (0: beta 0, the stiff
// limit) and density; `in.youngs` is then the largest, and compliance is on
// when it is above 0.
void prepareCompliance(const ClusterSet& cs, const std::vector<float>& mass, const ComplianceInputs& in,
                       ClusterCompliance& out, std::span<const double> clusterYoungs = {},
                       std::span<const double> clusterDensity = {});

// Points the sweeps at `c` (prepared for this step): beta, L and the shape
// offsets. A compliance that is not enabled leaves them null.
inline void useCompliance(SweepParams& params, ClusterCompliance& c) {
  if (!c.enabled()) return;
  params.beta = c.beta.data();
  params.lambda = c.lambda.data();
  params.shape = {c.shapeRest.data(), c.shapeMoment.data()};
  params.shapeGain = c.gain.data();
  params.rotationMetric = c.metric.data();
  params.shapeStep = c.step.data();
  params.complianceVersion = c.version;
}

}  // namespace csmfrac
