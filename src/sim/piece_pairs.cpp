// Pushing a piece pair apart, and taking its approach out (see
// sim/piece_contact.hpp).
#include <algorithm>
#include <cmath>

#include "sim/piece_contact.hpp"

namespace csmfrac {

namespace {

// How a pair's correction is shared, by inverse mass (a fixed vertex takes
// none): the vertex's share is returned, each corner's in w[i] (times its
// weight), their weighted sum in wt.
float pairWeights(const PiecePair& c, const std::vector<float>& mass, const std::vector<uint8_t>& fixed, float w[3],
                  float& wt) {
  wt = 0.0f;
  for (int i = 0; i < 3; ++i) {
    w[i] = fixed[c.triangle[i]] ? 0.0f : c.weight[i] / mass[c.triangle[i]];
    wt += c.weight[i] * w[i];
  }
  return fixed[c.vertex] ? 0.0f : 1.0f / mass[c.vertex];
}

}  // namespace

void projectPiecePairs(std::span<const PiecePair> pairs, float allowed, float friction, const std::vector<float>& mass,
                       const std::vector<uint8_t>& fixed, const std::vector<Vec3f>& start, std::vector<Vec3f>& p) {
  for (const PiecePair& c : pairs) {
    Vec3f q{}, moved{};  // the triangle's point, and how far it has moved this step
    for (int i = 0; i < 3; ++i) {
      q += p[c.triangle[i]] * c.weight[i];
      moved += (p[c.triangle[i]] - start[c.triangle[i]]) * c.weight[i];
    }
    const float gap = dot(p[c.vertex] - q, c.normal) + allowed;
    if (!(gap < 0.0f)) continue;
    float w[3], wt = 0.0f;
    const float wv = pairWeights(c, mass, fixed, w, wt);
    if (!(wv + wt > 0.0f)) continue;
    // Out along the normal, and friction on the slide of the step: held
    // while it is under friction times the depth, else shortened by that
    // (position-based friction, Macklin et al. 2014, in our words).
    Vec3f slide = (p[c.vertex] - start[c.vertex]) - moved;
    slide = slide - c.normal * dot(slide, c.normal);
    const float length = norm(slide), reach = friction * -gap;
    const Vec3f stop = length <= reach ? slide : slide * (reach / std::max(length, 1e-30f));
    const Vec3f change = c.normal * (-gap) - stop;
    const float s = 1.0f / (wv + wt);
    p[c.vertex] += change * (wv * s);
    for (int i = 0; i < 3; ++i) p[c.triangle[i]] -= change * (w[i] * s);
  }
}

void stopPairApproach(std::span<const PiecePair> pairs, float allowed, const std::vector<float>& mass,
                      const std::vector<uint8_t>& fixed, const std::vector<Vec3f>& p, std::vector<Vec3f>& vel) {
  for (const PiecePair& c : pairs) {
    Vec3f q{}, vt{};
    for (int i = 0; i < 3; ++i) {
      q += p[c.triangle[i]] * c.weight[i];
      vt += vel[c.triangle[i]] * c.weight[i];
    }
    if (dot(p[c.vertex] - q, c.normal) > allowed) continue;  // apart again
    const float vn = dot(vel[c.vertex] - vt, c.normal);
    if (!(vn < 0.0f)) continue;
    float w[3], wt = 0.0f;
    const float wv = pairWeights(c, mass, fixed, w, wt);
    if (!(wv + wt > 0.0f)) continue;
    const float impulse = -vn / (wv + wt);
    vel[c.vertex] += c.normal * (impulse * wv);
    for (int i = 0; i < 3; ++i) vel[c.triangle[i]] -= c.normal * (impulse * w[i]);
  }
}

}  // namespace csmfrac
