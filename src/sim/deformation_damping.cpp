// Internal damping (see the header). Two passes: each cluster's rigid
// velocity field, fitted independently (parallel when threads > 1), then
// one sequential pass over the member slots that sums every vertex's
// share, so the result does not depend on the thread count.
#include "sim/deformation_damping.hpp"

#include <algorithm>
#include <cmath>

#include "csmfrac/index.hpp"

namespace csmfrac {

float dampingShare(double perSecond, double dt) {
  if (!(perSecond > 0.0) || !(dt > 0.0)) return 0.0f;
  return float(-std::expm1(-perSecond * dt));
}

void dampDeformation(const ClusterSet& cs, const std::vector<Vec3f>& pos, const std::vector<float>& mass,
                     const std::vector<uint8_t>& pinned, float share, int threads, std::vector<Vec3f>& vel,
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
  const int64_t count = int64_t(clusters);
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads)) if (threads > 1)
  for (int64_t ci = 0; ci < count; ++ci) {
    const uint32_t c = uint32_t(ci);
    if (!cs.valid[c]) continue;
    const uint32_t begin = cs.offsets[c], end = cs.offsets[c + 1];
    double total = 0.0;
    Vec3d x{}, v{};
    for (uint32_t k = begin; k < end; ++k) {
      const uint32_t i = cs.memberVertex[k];
      const double w = double(mass[i]) / double(s.count[i]);
      total += w;
      x += pos[i].cast<double>() * w;
      v += vel[i].cast<double>() * w;
    }
    if (!(total > 0.0)) {
      s.center[c] = pos[cs.memberVertex[begin]].cast<double>();
      s.linear[c] = Vec3d{};
      s.angular[c] = Vec3d{};
      continue;
    }
    x = x / total;
    v = v / total;
    Vec3d momentum{};
    Mat3d inertia = Mat3d::zero();
    for (uint32_t k = begin; k < end; ++k) {
      const uint32_t i = cs.memberVertex[k];
      const double w = double(mass[i]) / double(s.count[i]);
      const Vec3d r = pos[i].cast<double>() - x;
      momentum += cross(r, vel[i].cast<double>() - v) * w;
      const double rr = dot(r, r);
      inertia += Mat3d::diagonal(rr, rr, rr) * w;
      inertia.addOuter(r * -w, r);
    }
    // A cluster squashed flat or onto a line has no inertia about some
    // axis: a little of the trace keeps the solve finite there.
    const double reg = 1e-6 * inertia.trace();
    inertia += Mat3d::diagonal(reg, reg, reg);
    Mat3d inv;
    const Vec3d omega = invert(inertia, inv, 1e-12) ? inv * momentum : Vec3d{};
    s.center[c] = x;
    s.linear[c] = v;
    s.angular[c] = omega;
  }
  s.delta.assign(n, Vec3d{});
  for (uint32_t c = 0; c < clusters; ++c) {
    if (!cs.valid[c]) continue;
    for (uint32_t k = cs.offsets[c]; k < cs.offsets[c + 1]; ++k) {
      const uint32_t i = cs.memberVertex[k];
      const Vec3d rigid = s.linear[c] + cross(s.angular[c], pos[i].cast<double>() - s.center[c]);
      s.delta[i] += (rigid - vel[i].cast<double>()) / double(s.count[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!pinned[i] && s.count[i] > 0.0f) vel[i] = (vel[i].cast<double>() + s.delta[i] * double(share)).cast<float>();
}

}  // namespace csmfrac
