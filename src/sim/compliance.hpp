// The clusters' compliance (material.youngs_modulus): shape matching with a
// Young's modulus, solved XPBD-style inside the sweeps (Macklin, Müller and
// Chentanez 2016, "XPBD: position-based simulation of compliant constrained
// dynamics", applied to a cluster's goals).
//
// Cluster c is a spring towards its goals, with the energy
//   U_c = k_c / 2 * sum_i w_i |x_i - g_i|^2,
// w_i the member's weight in the fit (its vertex mass m_i for the
// Gauss-Seidel sweeps, m_i over its cluster count for Jacobi) and
// g_i = R q_i + c its goal. Under a small strain e the deviation is e q_i,
// so U_c = k_c / 2 * e : (e A_c) with A_c = sum w_i q_i q_i^T; for an
// isotropic spread (A_c = tr(A_c) / 3 I) that is the energy mu |e|^2 V_c of
// a material with shear modulus mu and no Poisson effect (nu = 0, E = 2 mu)
// when
//   k_c = 6 mu V_c / tr(A_c) = 3 E V_c / tr(A_c),
// V_c the cluster's share of the volume: each member gives its vertex's
// volume m_i / density divided by the number of clusters that hold it, so
// the shares of all clusters add up to the body's volume.
//
// In one step, each fit of cluster c moves its free members by
//   dx_i = -(x_i - g_i + b_i L_i) / (1 + b_i),  L_i += dx_i,
// with b_i = beta_c m_i / w_i, beta_c = alpha / (k_c dt^2), and L_i the
// correction c has given member i so far this step (XPBD's multiplier over
// the mass). The sweeps converge to the implicit step of those springs,
// whatever their order or count: a member ends -b_i L_i from its goal.
// alpha: the update takes alpha (p - x) / dt into the velocity (thesis eq.
// 4.16), so a spring of alpha k would carry the loads; beta_c = alpha /
// (k_c dt^2) makes it k_c for any alpha. beta_c = 0 is the thesis's update
// (x_i = g_i, a rigid limit that the iteration count approaches more or
// less closely).
#pragma once

#include <cstdint>
#include <vector>

#include "core/mat3.hpp"
#include "sim/clusters.hpp"

namespace csmfrac {

struct ClusterCompliance {
  std::vector<float> beta;      // per cluster: alpha / (k_c dt^2); empty: every cluster rigid
  std::vector<Vec3f> lambda;    // per member slot: L_i, zeroed at every step's start
  std::vector<uint32_t> count;  // per vertex: valid clusters holding it (scratch)
  // What beta was computed for: rebuilt when clusters or masses change.
  uint64_t buildId = 0;
  std::size_t clusters = 0, invalid = 0, vertices = 0;
  double youngs = 0.0, density = 0.0, dt = 0.0, alpha = 0.0;
  bool enabled() const { return !beta.empty(); }
};

// The most beta may be: a modulus so small (below 1 Pa, which the scene
// reader refuses) that it would be infinite in float is held here.
inline constexpr float kMaxBeta = 1e30f;

struct ComplianceInputs {
  double youngs = 0.0;   // Pa; 0: the thesis's rigid update
  double density = 0.0;  // kg/m^3
  double dt = 0.0;       // s
  double alpha = 1.0;    // material.alpha
};

// beta of every valid cluster of `cs` from the vertex masses `mass`;
// recomputed only when the clusters, the masses or the inputs changed.
// youngs = 0 empties it. Also zeroes lambda (sized to the member slots)
// for the step about to run.
void prepareCompliance(const ClusterSet& cs, const std::vector<float>& mass, const ComplianceInputs& in,
                       ClusterCompliance& out);

}  // namespace csmfrac
