// Texture coordinates of the output surface (TexcoordSource, export.hpp):
// outer faces carry the input surface's UVs, looked up by rest position;
// every other face is box-mapped. Computed from rest positions only, so a
// piece's texture moves with its material however it deforms or breaks.
#include <algorithm>
#include <cmath>
#include <limits>

#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"

namespace csmfrac {

namespace {

float squaredDistanceToSegment(const Vec3f& p, const Vec3f& a, const Vec3f& b) {
  const Vec3f ab = b - a;
  const float length2 = squaredNorm(ab);
  const float t = length2 > 0.0f ? std::clamp(dot(p - a, ab) / length2, 0.0f, 1.0f) : 0.0f;
  return squaredNorm(p - (a + ab * t));
}

// Barycentric weights of p's projection onto the plane of (a, b, c),
// unclamped; false for a degenerate triangle.
bool barycentric(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c, std::array<float, 3>& w) {
  const Vec3f e0 = b - a, e1 = c - a, d = p - a;
  const float d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
  const float d20 = dot(d, e0), d21 = dot(d, e1);
  const float den = d00 * d11 - d01 * d01;
  if (!(den > 1e-30f * d00 * d11)) return false;
  w[1] = (d11 * d20 - d01 * d21) / den;
  w[2] = (d00 * d21 - d01 * d20) / den;
  w[0] = 1.0f - w[1] - w[2];
  return true;
}

// Squared distance from p to the triangle (a, b, c).
float squaredDistanceToTriangle(const Vec3f& p, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  std::array<float, 3> w{};
  if (barycentric(p, a, b, c, w) && w[0] >= 0.0f && w[1] >= 0.0f && w[2] >= 0.0f)
    return squaredNorm(p - (a * w[0] + b * w[1] + c * w[2]));
  return std::min({squaredDistanceToSegment(p, a, b), squaredDistanceToSegment(p, b, c),
                   squaredDistanceToSegment(p, c, a)});
}

// Whether the triangle (a, b, c) meets the cube [-h, h]^3: no separating
// axis among the cube's three, the triangle's normal and the nine crosses of
// an edge with a cube axis (the separating axis theorem).
bool triangleMeetsCube(const Vec3f& a, const Vec3f& b, const Vec3f& c, float h) {
  for (int k = 0; k < 3; ++k)
    if (std::min({a[k], b[k], c[k]}) > h || std::max({a[k], b[k], c[k]}) < -h) return false;
  auto separates = [&](const Vec3f& axis) {
    const float pa = dot(a, axis), pb = dot(b, axis), pc = dot(c, axis);
    const float r = h * (std::fabs(axis.x) + std::fabs(axis.y) + std::fabs(axis.z));
    return std::min({pa, pb, pc}) > r || std::max({pa, pb, pc}) < -r;
  };
  if (separates(cross(b - a, c - a))) return false;
  const Vec3f unit[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const Vec3f& edge : {b - a, c - b, a - c})
    for (const Vec3f& u : unit)
      if (separates(cross(u, edge))) return false;
  return true;
}

void bounds(std::span<const Vec3f> points, Vec3f& lo, Vec3f& hi) {
  lo = Vec3f{1.0f, 1.0f, 1.0f} * std::numeric_limits<float>::max();
  hi = -lo;
  for (const Vec3f& p : points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  if (points.empty()) lo = hi = Vec3f{};
}

}  // namespace

TexcoordSource::TexcoordSource(std::span<const Vec3f> restPositions) {
  bounds(restPositions, m_min, m_max);
  const float extent = std::max({m_max.x - m_min.x, m_max.y - m_min.y, m_max.z - m_min.z});
  m_invExtent = extent > 0.0f ? 1.0f / extent : 1.0f;
}

TexcoordSource::TexcoordSource(std::span<const Vec3f> restPositions, const TriangleSurface& input)
    : TexcoordSource(restPositions) {
  if (input.triangleTexcoords.empty()) return;
  m_inputPoints.reserve(input.points.size());
  for (const Vec3d& p : input.points) m_inputPoints.push_back(p.cast<float>());
  m_inputTris = input.triangles;
  const std::size_t n = m_inputTris.size();
  m_inputUv.resize(n);
  m_inputHasUv.assign(n, 0);
  for (std::size_t t = 0; t < n; ++t) {
    const std::array<uint32_t, 3>& corner = input.triangleTexcoords[t];
    if (std::find(corner.begin(), corner.end(), kInvalidIndex) != corner.end()) continue;
    for (int c = 0; c < 3; ++c) m_inputUv[t][std::size_t(c)] = input.texcoords[corner[std::size_t(c)]];
    m_inputHasUv[t] = 1;
    m_anyInputUv = true;
  }
  if (!m_anyInputUv) return;

  buildGrid();
}

// A grid of about one cell per triangle, cubic cells over the input's
// bounds; a triangle is listed in the cells it passes through (within the
// tolerance), not in every cell of its bounding box, so that the long
// slivers of a fan-triangulated polygon do not fill the grid.
void TexcoordSource::buildGrid() {
  Vec3f hi;
  bounds(m_inputPoints, m_gridMin, hi);
  const Vec3f size = hi - m_gridMin;
  const float extent = std::max({size.x, size.y, size.z, 1e-30f});
  const int perAxis = std::clamp(int(std::cbrt(double(m_inputTris.size()))), 1, 256);
  m_cellSize = extent / float(perAxis);
  for (int a = 0; a < 3; ++a) m_dims[std::size_t(a)] = std::clamp(int(size[a] / m_cellSize) + 1, 1, perAxis);
  // A face's centroid lies on its input triangle to float rounding; farther
  // than this, it is not on the input surface.
  m_tolerance = 1e-4f * extent;
  const float half = 0.5f * m_cellSize + m_tolerance;
  std::vector<std::pair<uint32_t, uint32_t>> entries;  // (cell, triangle)
  for (uint32_t t = 0; t < m_inputTris.size(); ++t) {
    const Tri& tri = m_inputTris[t];
    std::array<int, 3> lo{}, hiCell{};
    for (int a = 0; a < 3; ++a) {
      const float mn = std::min({m_inputPoints[tri[0]][a], m_inputPoints[tri[1]][a], m_inputPoints[tri[2]][a]});
      const float mx = std::max({m_inputPoints[tri[0]][a], m_inputPoints[tri[1]][a], m_inputPoints[tri[2]][a]});
      const int last = m_dims[std::size_t(a)] - 1;
      lo[std::size_t(a)] = std::clamp(int((mn - m_tolerance - m_gridMin[a]) / m_cellSize), 0, last);
      hiCell[std::size_t(a)] = std::clamp(int((mx + m_tolerance - m_gridMin[a]) / m_cellSize), 0, last);
    }
    for (int z = lo[2]; z <= hiCell[2]; ++z)
      for (int y = lo[1]; y <= hiCell[1]; ++y)
        for (int x = lo[0]; x <= hiCell[0]; ++x) {
          const Vec3f center = m_gridMin + Vec3f{float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f} * m_cellSize;
          if (!triangleMeetsCube(m_inputPoints[tri[0]] - center, m_inputPoints[tri[1]] - center,
                                 m_inputPoints[tri[2]] - center, half))
            continue;
          entries.emplace_back(uint32_t((uint32_t(z) * uint32_t(m_dims[1]) + uint32_t(y)) * uint32_t(m_dims[0]) +
                                        uint32_t(x)),
                               t);
        }
  }
  const std::size_t cells = std::size_t(m_dims[0]) * std::size_t(m_dims[1]) * std::size_t(m_dims[2]);
  m_cellStart.assign(cells + 1, 0);
  for (const auto& [cell, t] : entries) ++m_cellStart[cell + 1];
  for (std::size_t k = 0; k < cells; ++k) m_cellStart[k + 1] += m_cellStart[k];
  m_cellTris.resize(entries.size());
  std::vector<std::size_t> fill(m_cellStart.begin(), m_cellStart.end() - 1);
  for (const auto& [cell, t] : entries) m_cellTris[fill[cell]++] = t;
}

// The input triangle nearest p within the tolerance, or kInvalidIndex.
uint32_t TexcoordSource::inputTriangleAt(const Vec3f& p) const {
  std::array<int, 3> cell{};
  for (int a = 0; a < 3; ++a) {
    const float at = (p[a] - m_gridMin[a]) / m_cellSize;
    if (!(at > -1.0f && at < float(m_dims[std::size_t(a)]) + 1.0f)) return kInvalidIndex;  // NaN too
    cell[std::size_t(a)] = std::clamp(int(at), 0, m_dims[std::size_t(a)] - 1);
  }
  const std::size_t k = (std::size_t(cell[2]) * std::size_t(m_dims[1]) + std::size_t(cell[1])) * std::size_t(m_dims[0]) +
                        std::size_t(cell[0]);
  uint32_t best = kInvalidIndex;
  float bestDistance = m_tolerance * m_tolerance;
  for (std::size_t i = m_cellStart[k]; i < m_cellStart[k + 1]; ++i) {
    const Tri& tri = m_inputTris[m_cellTris[i]];
    const float d = squaredDistanceToTriangle(p, m_inputPoints[tri[0]], m_inputPoints[tri[1]], m_inputPoints[tri[2]]);
    if (d <= bestDistance) {
      bestDistance = d;
      best = m_cellTris[i];
    }
  }
  return best;
}

// p on the coordinate plane normal to `axis`: (u, v) along the next two
// axes in cyclic order, u reversed for a face looking down the axis, so that
// no face shows its texture mirrored.
TexCoord TexcoordSource::boxUv(const Vec3f& p, int axis, bool negative) const {
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const float u = negative ? m_max[a1] - p[a1] : p[a1] - m_min[a1];
  return {u * m_invExtent, (p[a2] - m_min[a2]) * m_invExtent};
}

void TexcoordSource::assign(const BoundarySurface& surface, std::span<const Vec3f> rest,
                            std::vector<TexCoord>& out) const {
  out.resize(3 * surface.triangles.size());
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const Tri& tri = surface.triangles[i];
    const Vec3f &p0 = rest[tri[0]], &p1 = rest[tri[1]], &p2 = rest[tri[2]];
    TexCoord* uv = &out[3 * i];
    if (m_anyInputUv && surface.tags[i] == FaceTag::Surface) {
      const uint32_t t = inputTriangleAt((p0 + p1 + p2) / 3.0f);
      std::array<float, 3> w{};
      if (t != kInvalidIndex && m_inputHasUv[t]) {
        const Tri& in = m_inputTris[t];
        const std::array<TexCoord, 3>& tuv = m_inputUv[t];
        const Vec3f &a = m_inputPoints[in[0]], &b = m_inputPoints[in[1]], &c = m_inputPoints[in[2]];
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k) {
          ok = barycentric(rest[tri[std::size_t(k)]], a, b, c, w);
          for (int j = 0; j < 2; ++j)
            uv[k][std::size_t(j)] = w[0] * tuv[0][std::size_t(j)] + w[1] * tuv[1][std::size_t(j)] + w[2] * tuv[2][std::size_t(j)];
        }
        if (ok) continue;
      }
    }
    const Vec3f n = cross(p1 - p0, p2 - p0);
    const Vec3f m{std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
    const int axis = m.x >= m.y && m.x >= m.z ? 0 : (m.y >= m.z ? 1 : 2);
    for (int k = 0; k < 3; ++k) uv[k] = boxUv(rest[tri[std::size_t(k)]], axis, n[axis] < 0.0f);
  }
}

}  // namespace csmfrac
