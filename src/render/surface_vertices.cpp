#include "render/surface_vertices.hpp"

#include <cmath>

namespace csmfrac::render {

namespace {

Vec3f faceNormal(std::span<const Vec3f> pos, const Tri& t) {
  return cross(pos[t[1]] - pos[t[0]], pos[t[2]] - pos[t[0]]);  // length: twice the area
}

void put(DrawVertex& d, const Vec3f& p, const Vec3f& n, const Rgb& c) {
  d.position[0] = p.x, d.position[1] = p.y, d.position[2] = p.z;
  d.normal[0] = n.x, d.normal[1] = n.y, d.normal[2] = n.z;
  d.color[0] = c.r, d.color[1] = c.g, d.color[2] = c.b;
}

}  // namespace

void surfaceVertices(std::span<const Vec3f> pos, const BoundarySurface& surface, const SurfaceStyle& style,
                     SurfaceScratch& k, std::vector<DrawVertex>& out) {
  const std::size_t n = surface.triangles.size();
  auto isCrack = [&](std::size_t i) { return style.cracks && surface.tags[i] == FaceTag::Crack; };
  k.faceNormal.resize(n);
  for (std::size_t i = 0; i < n; ++i) k.faceNormal[i] = faceNormal(pos, surface.triangles[i]);
  // vertex -> its smooth-shaded faces (counting sort)
  k.offsets.assign(pos.size() + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (!isCrack(i))
      for (uint32_t v : surface.triangles[i]) ++k.offsets[v + 1];
  for (std::size_t v = 0; v < pos.size(); ++v) k.offsets[v + 1] += k.offsets[v];
  k.faces.resize(k.offsets.back());
  for (std::size_t i = 0; i < n; ++i)
    if (!isCrack(i))
      for (uint32_t v : surface.triangles[i]) k.faces[k.offsets[v]++] = uint32_t(i);
  for (std::size_t v = pos.size(); v > 0; --v) k.offsets[v] = k.offsets[v - 1];
  k.offsets[0] = 0;

  const float cosCrease = std::cos(style.creaseDegrees * 3.14159265f / 180.0f);
  out.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri& t = surface.triangles[i];
    const bool crack = isCrack(i);
    const Rgb color = crack ? kCrackColor
                            : (style.pieceColors && i < surface.piece.size() ? pieceColor(surface.piece[i]) : kSurfaceColor);
    const Vec3f flat = normalized(k.faceNormal[i]);
    for (int c = 0; c < 3; ++c) {
      Vec3f normal = flat;
      if (!crack) {
        Vec3f sum{};
        for (uint32_t e = k.offsets[t[c]]; e < k.offsets[t[c] + 1]; ++e) {
          const Vec3f& other = k.faceNormal[k.faces[e]];
          if (dot(normalized(other), flat) >= cosCrease) sum += other;
        }
        if (squaredNorm(sum) > 0.0f) normal = normalized(sum);
      }
      put(out[3 * i + std::size_t(c)], pos[t[c]], normal, color);
    }
  }
}

}  // namespace csmfrac::render
