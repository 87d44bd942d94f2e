#include "render/surface_vertices.hpp"


namespace csmfrac::render {

namespace {

void put(DrawVertex& d, const Vec3f& p, const Vec3f& n, const Rgb& c) {
  d.position[0] = p.x, d.position[1] = p.y, d.position[2] = p.z;
  d.normal[0] = n.x, d.normal[1] = n.y, d.normal[2] = n.z;
  d.color[0] = c.r, d.color[1] = c.g, d.color[2] = c.b;
}

}  // namespace

void surfaceVertices(std::span<const Vec3f> pos, const BoundarySurface& surface, const SurfaceStyle& style,
                     SurfaceScratch& k, std::vector<DrawVertex>& out) {
  const std::size_t n = surface.triangles.size();
  cornerNormals(pos, surface, style.creaseDegrees, style.cracks, k.normals, k.cornerNormal);
  out.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tri& t = surface.triangles[i];
    const bool crack = style.cracks && surface.tags[i] == FaceTag::Crack;
    const Rgb color = crack ? kCrackColor
                            : (style.pieceColors && i < surface.piece.size() ? pieceColor(surface.piece[i]) : kSurfaceColor);
    for (int c = 0; c < 3; ++c)
      put(out[3 * i + std::size_t(c)], pos[t[c]], k.cornerNormal[3 * i + std::size_t(c)], color);
  }
}

}  // namespace csmfrac::render
