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

// What a member's fit needs: its start-of-step position, its velocity and
// its weight, mass / (clusters holding it).
struct MemberView {
  const std::vector<Vec3f>& pos;
  const std::vector<Vec3f>& vel;
  const std::vector<float>& mass;
  const std::vector<uint8_t>& pinned;
  const std::vector<float>& count;
  double dt;
  // Kinematic vertices were moved to their end-of-step targets by the
  // handles stage; the fit takes every member where it was at the start
  // of the step, so a turning handle is not seen as deformation.
  Vec3d at(uint32_t i) const {
    const Vec3d x = pos[i].cast<double>();
    return pinned[i] ? x - vel[i].cast<double>() * dt : x;
  }
  double weight(uint32_t i) const { return double(mass[i]) / double(count[i]); }
};

// The rigid velocity field of cluster c: centre, linear and angular velocity.
void fitRigidVelocity(const ClusterSet& cs, uint32_t c, const MemberView& m, DampingScratch& s) {
  const uint32_t begin = cs.offsets[c], end = cs.offsets[c + 1];
  double total = 0.0;
  Vec3d x{}, v{};
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t i = cs.memberVertex[k];
    total += m.weight(i);
    x += m.at(i) * m.weight(i);
    v += m.vel[i].cast<double>() * m.weight(i);
  }
  s.center[c] = m.at(cs.memberVertex[begin]);
  s.linear[c] = Vec3d{};
  s.angular[c] = Vec3d{};
  if (!(total > 0.0)) return;
  x = x / total;
  v = v / total;
  Vec3d momentum{};
  Mat3d inertia = Mat3d::zero();
  for (uint32_t k = begin; k < end; ++k) {
    const uint32_t i = cs.memberVertex[k];
    const double w = m.weight(i);
    const Vec3d r = m.at(i) - x;
    momentum += cross(r, m.vel[i].cast<double>() - v) * w;
    const double rr = dot(r, r);
    inertia += Mat3d::diagonal(rr, rr, rr) * w;
    inertia.addOuter(r * -w, r);
  }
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
  s.center[c] = x;
  s.linear[c] = v;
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
  s.center.resize(clusters);
  s.linear.resize(clusters);
  s.angular.resize(clusters);
  const MemberView members{pos, vel, mass, pinned, s.count, double(dt)};
  const int64_t count = int64_t(clusters);
  // One thread per 1024 clusters at most, as the Jacobi sweep: below that
  // a thread costs more to start than its share of the fits.
  const int use = int(std::clamp<int64_t>(count / kClustersPerThread, 1, std::max(1, threads)));
#pragma omp parallel for schedule(static) num_threads(use) if (use > 1)
  for (int64_t c = 0; c < count; ++c)
    if (cs.valid[uint32_t(c)]) fitRigidVelocity(cs, uint32_t(c), members, s);
  s.delta.assign(n, Vec3d{});
  for (uint32_t c = 0; c < clusters; ++c) {
    if (!cs.valid[c]) continue;
    for (uint32_t k = cs.offsets[c]; k < cs.offsets[c + 1]; ++k) {
      const uint32_t i = cs.memberVertex[k];
      const Vec3d rigid = s.linear[c] + cross(s.angular[c], members.at(i) - s.center[c]);
      s.delta[i] += (rigid - vel[i].cast<double>()) / double(s.count[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!pinned[i] && s.count[i] > 0.0f) vel[i] = (vel[i].cast<double>() + s.delta[i] * double(share)).cast<float>();
}

}  // namespace csmfrac
