#include "sim/compliance.hpp"

#include <algorithm>

namespace csmfrac {

namespace {

bool upToDate(const ClusterCompliance& out, const ClusterSet& cs, std::size_t vertices, const ComplianceInputs& in) {
  return out.enabled() && out.buildId == cs.buildId && out.clusters == cs.size() &&
         out.invalid == cs.invalidCount && out.vertices == vertices && out.youngs == in.youngs &&
         out.density == in.density && out.dt == in.dt && out.alpha == in.alpha;
}

}  // namespace

void prepareCompliance(const ClusterSet& cs, const std::vector<float>& mass, const ComplianceInputs& in,
                       ClusterCompliance& out) {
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
    // beta = alpha / (k dt^2) with k = 3 E V / tr(A), V = share / density.
    const double scale = in.alpha * in.density / (3.0 * in.youngs * in.dt * in.dt);
    for (uint32_t c = 0; c < cs.size(); ++c) {
      if (!cs.valid[c]) continue;
      double trA = 0.0, share = 0.0;
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
        const uint32_t v = cs.memberVertex[s];
        const Vec3d q = cs.memberRestOffset[s].cast<double>();
        trA += double(cs.memberWeight[s]) * dot(q, q);
        share += double(mass[v]) / double(out.count[v]);
      }
      out.beta[c] = share > 0.0 ? float(std::min(scale * trA / share, double(kMaxBeta))) : 0.0f;
    }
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
