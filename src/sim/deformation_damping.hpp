// Internal damping of the material: each step removes a share of every
// cluster's non-rigid velocity and keeps its rigid motion (the damping of
// Müller et al.'s position-based dynamics, §3.5, done per cluster).
#pragma once

#include <cstdint>
#include <vector>

#include "core/mat3.hpp"
#include "sim/clusters.hpp"

namespace csmfrac {

// Per-cluster rigid velocity fields and per-vertex sums, kept between
// steps so a step allocates nothing.
struct DampingScratch {
  std::vector<float> count;  // valid clusters holding each vertex
  std::vector<Vec3d> center, linear, angular;  // per cluster: x_cm, v_cm, omega
  std::vector<Vec3d> delta;  // per vertex: mean over its clusters of v_rigid - v
};

// The share of non-rigid velocity a rate of `perSecond` removes in one
// step of `dt` seconds: 1 - exp(-rate dt), in [0, 1).
float dampingShare(double perSecond, double dt);

// For every valid cluster, the rigid velocity field (v_cm + omega x r)
// that has the members' linear and angular momentum, weighing each member
// by mass / (number of clusters holding it); then every free vertex moves
// `share` of the way from its velocity to the average of its clusters'
// fields. With those weights the change keeps the total linear and angular
// momentum of the free vertices exactly (each cluster's residuals sum to
// zero, in force and in torque), and it never adds kinetic energy for a
// share in [0, 1]: the average of the clusters' projections onto
// non-rigid motion has norm at most 1 in the mass metric. Rigid motion of
// a cluster is not damped, so a body falls, spins and is carried by its
// handles as before; vibration, flapping and the ringing a crack releases
// die out at `share` per step.
void dampDeformation(const ClusterSet& cs, const std::vector<Vec3f>& pos, const std::vector<float>& mass,
                     const std::vector<uint8_t>& pinned, float share, int threads, std::vector<Vec3f>& vel,
                     DampingScratch& scratch);

}  // namespace csmfrac
