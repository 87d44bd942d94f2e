// Draws a World as the renderer and the viewer show it.
#pragma once

#include <span>
#include <vector>

#include "csmfrac/world.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "render/surface_vertices.hpp"

namespace csmfrac::render {

struct WorldView {
  OrbitCamera camera;
  FrameStyle frame;
  SurfaceStyle surface;
  std::vector<ColliderSpec> colliders;  // drawn where their keyframes have them at `time`
  double time = 0.0;                    // seconds
};

// Draws `colliders` with the view from now on: the ground grid moves onto
// the floor plane, if there is one (see render/collider_mesh.hpp).
void showColliders(WorldView& view, const std::vector<ColliderSpec>& colliders);

// The camera framing the rest shape, and the ground grid some way under it
// (on the floor, for a world with a floor plane; the world's colliders drawn).
// `aimLow` (in rest extents) aims below the centre and steps back, to keep
// falling pieces in a fixed camera's view (the renderer); the viewer,
// whose user moves the camera, aims at the centre.
WorldView defaultView(const World& world, float aimLow = 0.3f);
// The same for a rest shape given by its points (a run read back from files).
WorldView defaultView(std::span<const Vec3f> rest, float aimLow = 0.3f);

// Turns `view`'s camera to the pieces where they are now: aimed at the
// centre of the bounds of the surface's pieces (pieces with under 1% of its
// triangles left out, so a crumb flying off does not pull the view away),
// from at least `minDistance` (the framing of the rest shape) and far
// enough to hold those bounds.
void followPieces(WorldView& view, float minDistance, std::span<const Vec3f> positions,
                  const BoundarySurface& surface);

class WorldPainter {
 public:
  // Draws into the bound framebuffer (a current GL 3.3 core context needed).
  void paint(const World& world, const WorldView& view, int width, int height,
             const std::vector<Vec3f>& lines = {}, Rgb lineColor = {0.1f, 0.1f, 0.1f});
  // A surface at `positions` (a frame read back from a run's files).
  void paint(std::span<const Vec3f> positions, const BoundarySurface& surface, const WorldView& view, int width,
             int height, const std::vector<Vec3f>& lines = {}, Rgb lineColor = {0.1f, 0.1f, 0.1f});

 private:
  SurfaceRenderer m_renderer;
  SurfaceScratch m_scratch;
  std::vector<DrawVertex> m_vertices;
};

}  // namespace csmfrac::render
