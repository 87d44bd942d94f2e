// The triangles of a world's boundary surface as vertex data for drawing:
// outer faces shaded smooth (at each corner, the area-weighted normals of
// the outer faces around the vertex that turn less than the crease angle
// from this face: curved surfaces look round, a cube keeps its edges, and a
// crack does not bend them), crack faces flat (their own face normal) and
// in the crack colour. CPU only, so it is tested without GL.
#pragma once

#include <span>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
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
  float creaseDegrees = 40.0f;  // faces turned further apart do not share a normal
};

// Kept between calls: no allocation once big enough.
struct SurfaceScratch {
  std::vector<Vec3f> faceNormal;  // area-weighted (half the cross product's length is the area)
  std::vector<uint32_t> offsets, faces;  // vertex -> smooth-shaded faces around it
};

// Three vertices per triangle of `surface`, positions from `pos`.
void surfaceVertices(std::span<const Vec3f> pos, const BoundarySurface& surface, const SurfaceStyle& style,
                     SurfaceScratch& scratch, std::vector<DrawVertex>& out);

}  // namespace csmfrac::render
