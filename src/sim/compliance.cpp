#include "sim/compliance.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <atomic>

namespace csmfrac {

namespace {

bool upToDate(const ClusterCompliance& out, const ClusterSet& cs, std::size_t vertices, const ComplianceInputs& in) {
  return out.enabled() && out.buildId == cs.buildId && out.clusters == cs.size() &&
         out.invalid == cs.invalidCount && out.vertices == vertices && out.youngs == in.youngs &&
         out.density == in.density && out.dt == in.dt && out.alpha == in.alpha;
}

Eigen::Vector3d toEigen(const Vec3f& v) { return {double(v.x), double(v.y), double(v.z)}; }
Vec3f toVec3f(const Eigen::Vector3d& v) { return {float(v.x()), float(v.y()), float(v.z())}; }

// Cluster c's shape offsets d_i = q_i - M_c q_i and gains 1 / max(h_i, 1)
// into `out` (see compliance.hpp); returns tr(A_c).
double shapeOffsets(const ClusterSet& cs, uint32_t c, ClusterCompliance& out) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    const Eigen::Vector3d q = toEigen(cs.memberRestOffset[s]);
    a += double(cs.memberWeight[s]) * q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  const double mean = a.trace() / 3.0;
  Eigen::Vector3d scale, inverse;
  for (int k = 0; k < 3; ++k) {
    const double spread = eig.eigenvalues()(k);
    scale(k) = spread * kMaxShapeScale > mean ? mean / spread : kMaxShapeScale;
    inverse(k) = spread > 0.0 ? 1.0 / spread : 0.0;
  }
  const Eigen::Matrix3d& e = eig.eigenvectors();
  const Eigen::Matrix3d metric = e * scale.asDiagonal() * e.transpose();
  for (int k = 0; k < 9; ++k) out.metric[c][std::size_t(k)] = float(metric(k % 3, k / 3));  // column-major
  const Eigen::Matrix3d keep = Eigen::Matrix3d::Identity() - metric;
  const Eigen::Matrix3d invA = e * inverse.asDiagonal() * e.transpose();
  const std::array<float, 9>& m = cs.invAqq[c];  // the fit's, column-major
  Eigen::Matrix3d invAqq;
  invAqq << m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8];
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    const Eigen::Vector3d q = toEigen(cs.memberRestOffset[s]);
    const Eigen::Vector3d d = keep * q;
    out.shapeRest[s] = toVec3f(q - d);
    out.shapeMoment[s] = toVec3f(invAqq * d);
    const double h = 1.0 - double(cs.memberWeight[s]) * q.dot(invA * d);
    out.gain[s] = float(1.0 / std::max(h, 1.0));
  }
  return a.trace();
}

}  // namespace

void prepareCompliance(const ClusterSet& cs, const std::vector<float>& mass, const ComplianceInputs& in,
                       ClusterCompliance& out, std::span<const double> clusterYoungs,
                       std::span<const double> clusterDensity) {
  if (in.youngs <= 0.0) {
    out = ClusterCompliance{};
    return;
  }
  if (!upToDate(out, cs, mass.size(), in)) {
    out.count.assign(mass.size(), 0);
    for (uint32_t c = 0; c < cs.size(); ++c)
      if (cs.valid[c])
        for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) ++out.count[cs.memberVertex[s]];
    out.beta.assign(cs.size(), 0.0f);
    out.shapeRest = cs.memberRestOffset;
    out.shapeMoment.assign(cs.memberCount(), Vec3f{});
    out.gain.assign(cs.memberCount(), 1.0f);
    out.metric.assign(cs.size(), RotationMetric{1, 0, 0, 0, 1, 0, 0, 0, 1});
    out.step.assign(cs.memberCount(), -1.0f);
    // beta = alpha / (k dt^2) with k = 3 E V / tr(A), V = share / density.
    const double uniform = in.alpha * in.density / (3.0 * in.youngs * in.dt * in.dt);
    const bool perCluster = clusterYoungs.size() == cs.size() && clusterDensity.size() == cs.size();
    for (uint32_t c = 0; c < cs.size(); ++c) {
      if (!cs.valid[c]) continue;
      const double youngs = perCluster ? clusterYoungs[c] : in.youngs;
      const double scale =
          !perCluster ? uniform : youngs > 0.0 ? in.alpha * clusterDensity[c] / (3.0 * youngs * in.dt * in.dt) : 0.0;
      double share = 0.0;
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
        const uint32_t v = cs.memberVertex[s];
        share += double(mass[v]) / double(out.count[v]);
      }
      const double trA = shapeOffsets(cs, c, out);
      out.beta[c] = share > 0.0 ? float(std::min(scale * trA / share, double(kMaxBeta))) : 0.0f;
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s)
        out.step[s] = -out.gain[s] / (1.0f + out.gain[s] * out.beta[c]);
    }
    static std::atomic<uint64_t> versions{0};
    out.version = ++versions;
    out.buildId = cs.buildId;
    out.clusters = cs.size();
    out.invalid = cs.invalidCount;
    out.vertices = mass.size();
    out.youngs = in.youngs;
    out.density = in.density;
    out.dt = in.dt;
    out.alpha = in.alpha;
  }
  out.lambda.assign(cs.memberCount(), Vec3f{});
}

}  // namespace csmfrac
