// Internal damping (see the header). Two passes: each cluster's rigid
// velocity field, fitted independently (parallel when threads > 1), then
// one sequential pass over the member slots that sums every vertex's
// share, so the result does not depend on the thread count.
#include "sim/deformation_damping.hpp"

#include <algorithm>
#include <cmath>

namespace csmfrac {

namespace {

constexpr int64_t kClustersPerThread = 1024;

// The rigid velocity field of cluster c: centre, linear and angular
// velocity. One pass over the members: the moments are taken about the
// first member's start (d = x - x_first, small, so nothing cancels) and
// moved to the centroid afterwards.
void fitRigidVelocity(const ClusterSet& cs, uint32_t c, const std::vector<Vec3f>& vel, DampingScratch& s) {
  const uint32_t begin = cs.offsets[c], end = cs.offsets[c + 1];
  const Vec3d origin = s.start[cs.memberVertex[begin]];
  double total = 0.0;
  Vec3d d{}, v{}, dxv{};
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;  // sum w d d^T
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t i = cs.memberVertex[k];
    const double w = s.weight[i];
    const Vec3d r = s.start[i] - origin;
    const Vec3d u = vel[i].cast<double>();
    total += w;
    d += r * w;
    v += u * w;
    dxv += cross(r, u) * w;
    xx += w * r.x * r.x;
    yy += w * r.y * r.y;
    zz += w * r.z * r.z;
    xy += w * r.x * r.y;
    xz += w * r.x * r.z;
    yz += w * r.y * r.z;
  }
  s.center[c] = origin;
  s.linear[c] = Vec3d{};
  s.angular[c] = Vec3d{};
  if (!(total > 0.0)) return;
  const Vec3d mean = d / total, velocity = v / total;
  // About the centroid: L = sum w d x v - M d_mean x v_mean, and the
  // second moment C = sum w d d^T - M d_mean d_mean^T; I = tr(C) 1 - C.
  const Vec3d momentum = dxv - cross(mean, velocity) * total;
  xx -= total * mean.x * mean.x;
  yy -= total * mean.y * mean.y;
  zz -= total * mean.z * mean.z;
  xy -= total * mean.x * mean.y;
  xz -= total * mean.x * mean.z;
  yz -= total * mean.y * mean.z;
  const double tr = xx + yy + zz;
  const Mat3d inertia{{tr - xx, -xy, -xz}, {-xy, tr - yy, -yz}, {-xz, -yz, tr - zz}};
  // Only a cluster squashed onto a line has no inertia about some axis
  // (invert's relative test rejects it); a little of the trace keeps the
  // solve finite there. Elsewhere the solve is exact, so each cluster's
  // torque residual is zero and angular momentum is kept.
  Mat3d inv;
  Vec3d omega{};
  if (invert(inertia, inv, 1e-12)) {
    omega = inv * momentum;
  } else {
    const double reg = 1e-6 * inertia.trace();
    if (invert(inertia + Mat3d::diagonal(reg, reg, reg), inv, 1e-12)) omega = inv * momentum;
  }
  s.center[c] = origin + mean;
  s.linear[c] = velocity;
  s.angular[c] = omega;
}

}  // namespace

float dampingShare(double perSecond, double dt) {
  if (!(perSecond > 0.0) || !(dt > 0.0)) return 0.0f;
  return float(-std::expm1(-perSecond * dt));
}

void dampDeformation(const ClusterSet& cs, const std::vector<Vec3f>& pos, const std::vector<float>& mass,
                     const std::vector<uint8_t>& pinned, float dt, float share, int threads, std::vector<Vec3f>& vel,
                     DampingScratch& s) {
  if (!(share > 0.0f)) return;
  const std::size_t n = pos.size(), clusters = cs.size();
  s.count.assign(n, 0.0f);
  for (uint32_t c = 0; c < clusters; ++c)
    if (cs.valid[c])
      for (uint32_t k = cs.offsets[c]; k < cs.offsets[c + 1]; ++k) s.count[cs.memberVertex[k]] += 1.0f;
  // Per vertex, once: the fit's weight, mass / (clusters holding it), and
  // where the vertex was at the start of the step. Kinematic vertices were
  // moved to their end-of-step targets by the handles stage; the fit takes
  // them where they were, so a turning handle is not seen as deformation.
  s.weight.resize(n);
  s.start.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.weight[i] = s.count[i] > 0.0f ? double(mass[i]) / double(s.count[i]) : 0.0;
    const Vec3d x = pos[i].cast<double>();
    s.start[i] = pinned[i] ? x - vel[i].cast<double>() * double(dt) : x;
  }
  s.center.resize(clusters);
  s.linear.resize(clusters);
  s.angular.resize(clusters);
  const int64_t count = int64_t(clusters);
  // One thread per 1024 clusters at most, as the Jacobi sweep: below that
  // a thread costs more to start than its share of the fits.
  const int use = int(std::clamp<int64_t>(count / kClustersPerThread, 1, std::max(1, threads)));
#pragma omp parallel for schedule(static) num_threads(use) if (use > 1)
  for (int64_t c = 0; c < count; ++c)
    if (cs.valid[uint32_t(c)]) fitRigidVelocity(cs, uint32_t(c), vel, s);
  s.delta.assign(n, Vec3d{});
  for (uint32_t c = 0; c < clusters; ++c) {
    if (!cs.valid[c]) continue;
    for (uint32_t k = cs.offsets[c]; k < cs.offsets[c + 1]; ++k) {
      const uint32_t i = cs.memberVertex[k];
      const Vec3d rigid = s.linear[c] + cross(s.angular[c], s.start[i] - s.center[c]);
      s.delta[i] += rigid - vel[i].cast<double>();
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!pinned[i] && s.count[i] > 0.0f)
      vel[i] = (vel[i].cast<double>() + s.delta[i] * (double(share) / double(s.count[i]))).cast<float>();
}

}  // namespace csmfrac
