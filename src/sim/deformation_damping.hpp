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
  std::vector<float> count;    // valid clusters holding each vertex
  std::vector<double> weight;  // mass / count
  std::vector<Vec3d> start;    // position at the start of the step
  std::vector<Vec3d> center, linear, angular;  // per cluster: x_cm, v_cm, omega
  std::vector<Vec3d> delta;  // per vertex: sum over its clusters of v_rigid - v
};

// The share of non-rigid velocity a rate of `perSecond` removes in one
// step of `dt` seconds: 1 - exp(-rate dt), in [0, 1].
float dampingShare(double perSecond, double dt);

// For every valid cluster, the rigid velocity field (v_cm + omega x r)
// that has the members' linear and angular momentum, weighing each member
// by mass / (number of clusters holding it), with every member where it
// was at the start of the step (`pos` holds kinematic vertices at their
// targets, t + dt; their start is pos - dt vel); then every free vertex
// moves `share` of the way from its velocity to the average of its
// clusters' fields. Kinematic (pinned) vertices take part in the fits but
// keep their velocities, so a handle carries and drags the material next
// to it. In a piece that no handle holds, the change keeps the total
// linear and angular momentum (each cluster's residuals sum to zero, in
// force and in torque; exact up to rounding), and for a share in [0, 1] it
// never adds kinetic energy: the average of the clusters' projections onto
// non-rigid motion has norm at most 1 in the mass metric (also with
// handles at rest; a moving handle may speed up the material it drags).
// Rigid motion of a cluster is not damped, so a body falls and spins as
// before; vibration, flapping and the ringing a crack releases die out at
// `share` per step. The fits run on `threads` threads, the gather on one,
// so the result does not depend on the thread count.
void dampDeformation(const ClusterSet& cs, const std::vector<Vec3f>& pos, const std::vector<float>& mass,
                     const std::vector<uint8_t>& pinned, float dt, float share, int threads, std::vector<Vec3f>& vel,
                     DampingScratch& scratch);

}  // namespace csmfrac
