#include "sim/compliance.hpp"

#include <algorithm>

namespace csmfrac {

namespace {

bool upToDate(const ClusterCompliance& out, const ClusterSet& cs, std::size_t vertices, double youngs,
              double density, double dt) {
  return out.enabled() && out.buildId == cs.buildId && out.clusters == cs.size() &&
         out.invalid == cs.invalidCount && out.vertices == vertices && out.youngs == youngs &&
         out.density == density && out.dt == dt;
}

}  // namespace

void prepareCompliance(const ClusterSet& cs, const std::vector<float>& mass, double youngs, double density, double dt,
                       ClusterCompliance& out) {
  if (youngs <= 0.0) {
    out = ClusterCompliance{};
    return;
  }
  if (!upToDate(out, cs, mass.size(), youngs, density, dt)) {
    out.count.assign(mass.size(), 0);
    for (uint32_t c = 0; c < cs.size(); ++c)
      if (cs.valid[c])
        for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) ++out.count[cs.memberVertex[s]];
    out.beta.assign(cs.size(), 0.0f);
    // beta = 1 / (k dt^2) with k = 3 E V / tr(A), V = share / density.
    const double scale = density / (3.0 * youngs * dt * dt);
    for (uint32_t c = 0; c < cs.size(); ++c) {
      if (!cs.valid[c]) continue;
      double trA = 0.0, share = 0.0;
      for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
        const uint32_t v = cs.memberVertex[s];
        const Vec3d q = cs.memberRestOffset[s].cast<double>();
        trA += double(mass[v]) * dot(q, q);
        share += double(mass[v]) / double(out.count[v]);
      }
      out.beta[c] = share > 0.0 ? float(scale * trA / share) : 0.0f;
    }
    out.buildId = cs.buildId;
    out.clusters = cs.size();
    out.invalid = cs.invalidCount;
    out.vertices = mass.size();
    out.youngs = youngs;
    out.density = density;
    out.dt = dt;
  }
  out.lambda.assign(cs.memberCount(), Vec3f{});
}

}  // namespace csmfrac
