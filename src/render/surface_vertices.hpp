// The triangles of a world's boundary surface as vertex data for drawing,
// with the shading normals of mesh/surface_normals.hpp (outer faces smooth
// within the crease angle, crack faces flat) and crack faces in the crack
// colour. CPU only, so it is tested without GL.
#pragma once

#include <span>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/surface_normals.hpp"
#include "render/palette.hpp"

namespace csmfrac::render {

struct DrawVertex {
  float position[3];
  float normal[3];
  float color[3];
};

struct SurfaceStyle {
  bool pieceColors = false;    // outer faces in their piece's colour
  bool cracks = true;          // crack faces in the crack colour, flat (else as outer faces)
  float creaseDegrees = kDefaultCreaseDegrees;  // faces turned further apart do not share a normal
};

// Kept between calls: no allocation once big enough.
struct SurfaceScratch {
  NormalScratch normals;
  std::vector<Vec3f> cornerNormal;  // 3 per triangle
};

// Three vertices per triangle of `surface`, positions from `pos`.
void surfaceVertices(std::span<const Vec3f> pos, const BoundarySurface& surface, const SurfaceStyle& style,
                     SurfaceScratch& scratch, std::vector<DrawVertex>& out);

}  // namespace csmfrac::render
