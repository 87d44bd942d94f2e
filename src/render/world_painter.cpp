#include "render/world_painter.hpp"

#include <algorithm>
#include <cmath>

namespace csmfrac::render {

WorldView defaultView(const World& world, float aimLow) {
  WorldView view;
  const std::span<const Vec3f> rest = world.restPositions();
  view.camera = frameBounds(rest);
  float lo = rest.empty() ? 0.0f : rest[0].y, extent = 0.0f;
  Vec3f a = rest.empty() ? Vec3f{} : rest[0], b = a;
  for (const Vec3f& p : rest) {
    lo = std::min(lo, p.y);
    for (int k = 0; k < 3; ++k) a[k] = std::min(a[k], p[k]), b[k] = std::max(b[k], p[k]);
  }
  extent = std::max({b.x - a.x, b.y - a.y, b.z - a.z, 1e-6f});
  view.frame.groundY = lo - 1.2f * extent;
  // Aimed a little low and from further away: pieces fall (there is no
  // floor in the simulation; the grid is a visual reference).
  view.camera.target.y -= aimLow * extent;
  view.camera.distance *= 1.0f + aimLow * 0.8f;
  view.frame.gridExtent = 2.0f * extent;
  view.frame.gridStep = std::pow(10.0f, std::floor(std::log10(extent))) * 0.1f * 2.0f;
  return view;
}

void WorldPainter::paint(const World& world, const WorldView& view, int width, int height,
                         const std::vector<Vec3f>& lines, Rgb lineColor) {
  surfaceVertices(world.positions(), world.surface(), view.surface, m_scratch, m_vertices);
  m_renderer.draw(m_vertices, view.camera, width, height, view.frame, lines, lineColor);
}

}  // namespace csmfrac::render
