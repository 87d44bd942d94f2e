#include "render/world_painter.hpp"

#include "render/collider_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace csmfrac::render {

WorldView defaultView(const World& world, float aimLow) {
  WorldView view = defaultView(world.restPositions(), aimLow);
  showColliders(view, world.settings().colliders);
  view.time = world.time();
  return view;
}

void showColliders(WorldView& view, const std::vector<ColliderSpec>& colliders) {
  view.colliders = colliders;
  float y = 0.0f;
  if (floorHeight(colliders, y)) view.frame.groundY = y;
}

WorldView defaultView(std::span<const Vec3f> rest, float aimLow) {
  WorldView view;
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

void followPieces(WorldView& view, float minDistance, std::span<const Vec3f> positions,
                  const BoundarySurface& surface) {
  std::map<uint32_t, std::size_t> triangles;  // per piece
  for (uint32_t p : surface.piece) ++triangles[p];
  const std::size_t least = surface.triangles.size() / 100;
  std::vector<Vec3f> points;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i)
    if (triangles[surface.piece[i]] >= least)
      for (uint32_t v : surface.triangles[i]) points.push_back(positions[v]);
  if (points.empty())  // shattered into crumbs: all of them
    for (const Tri& t : surface.triangles)
      for (uint32_t v : t) points.push_back(positions[v]);
  if (points.empty()) return;
  const OrbitCamera framed = frameBounds(points);
  view.camera.target = framed.target;
  view.camera.distance = std::max(minDistance, framed.distance);
}

void WorldPainter::paint(const World& world, const WorldView& view, int width, int height,
                         const std::vector<Vec3f>& lines, Rgb lineColor) {
  WorldView now = view;
  now.time = world.time();
  paint(world.positions(), world.surface(), now, width, height, lines, lineColor);
}

void WorldPainter::paint(std::span<const Vec3f> positions, const BoundarySurface& surface, const WorldView& view,
                         int width, int height, const std::vector<Vec3f>& lines, Rgb lineColor) {
  surfaceVertices(positions, surface, view.surface, m_scratch, m_vertices);
  appendColliderTriangles(view.colliders, view.time, view.camera.target, view.frame.gridExtent, m_vertices);
  m_renderer.draw(m_vertices, view.camera, width, height, view.frame, lines, lineColor);
}

}  // namespace csmfrac::render
