// Shading normals of a boundary surface, one per triangle corner: outer
// faces smooth (at each corner, the area-weighted normals of the outer faces
// around the vertex that turn less than the crease angle from this face:
// curved surfaces look round, a cube keeps its edges, and a crack does not
// bend them), crack faces flat (their own face normal). The renderer draws
// with them and the OBJ and glTF writers write them, so every tool shades a
// piece alike.
#pragma once

#include <span>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

inline constexpr float kDefaultCreaseDegrees = 40.0f;

// Kept between calls: no allocation once big enough.
struct NormalScratch {
  std::vector<Vec3f> faceNormal;         // area-weighted (half the cross product's length is the area)
  std::vector<uint32_t> offsets, faces;  // vertex -> smooth-shaded faces around it
};

// Three unit normals per triangle of `surface` (corner c of triangle i at
// 3 i + c), from positions `pos`. `flatCracks` false shades crack faces as
// outer ones. A degenerate face gets a zero normal.
void cornerNormals(std::span<const Vec3f> pos, const BoundarySurface& surface, float creaseDegrees, bool flatCracks,
                   NormalScratch& scratch, std::vector<Vec3f>& out);

// The corners made distinct: a vertex id with one normal (and one texture
// coordinate, where `uv` is given, 3 per triangle). `corner[3 i + c]`
// indexes `vertex`, `normal` and `uv`; corners of one vertex that share a
// normal and a texture coordinate (bit for bit) share an entry. Entries are
// in order of first use.
struct ShadedCorners {
  std::vector<uint32_t> vertex;
  std::vector<Vec3f> normal;
  std::vector<TexCoord> uv;  // empty without `uv`
  std::vector<uint32_t> corner;
};
ShadedCorners distinctCorners(const BoundarySurface& surface, std::span<const Vec3f> normals,
                              std::span<const TexCoord> uv = {});

}  // namespace csmfrac
