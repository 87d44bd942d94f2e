// What the renderer draws, checked without OpenGL: normals and colours of
// the surface's triangles.
#include <gtest/gtest.h>

#include <cmath>

#include "render/surface_vertices.hpp"
#include "test_meshes.hpp"

namespace csmfrac::render {
namespace {

Vec3f normalOf(const DrawVertex& d) { return {d.normal[0], d.normal[1], d.normal[2]}; }
Vec3f positionOf(const DrawVertex& d) { return {d.position[0], d.position[1], d.position[2]}; }
bool hasColor(const DrawVertex& d, Rgb c) { return d.color[0] == c.r && d.color[1] == c.g && d.color[2] == c.b; }

// A box's faces meet at 90 degrees, past the crease angle: every corner of
// a face gets exactly that face's outward normal, and faces keep flat.
TEST(RenderSurface, BoxKeepsItsEdgesAndNormalsPointOut) {
  const TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  const BoundarySurface surface = extractBoundary(mesh);
  SurfaceScratch scratch;
  std::vector<DrawVertex> out;
  surfaceVertices(mesh.restPos, surface, SurfaceStyle{}, scratch, out);
  ASSERT_EQ(out.size(), 3 * surface.triangles.size());
  ASSERT_EQ(surface.triangles.size(), 6u * 2u * 4u);  // 6 faces of 2 x 2 cells, 2 triangles each
  const Vec3f center{0.5f, 0.5f, 0.5f};
  for (std::size_t i = 0; i < out.size(); i += 3) {
    const Vec3f a = positionOf(out[i]), b = positionOf(out[i + 1]), c = positionOf(out[i + 2]);
    const Vec3f face = normalized(cross(b - a, c - a));
    EXPECT_GT(dot(face, (a + b + c) * (1.0f / 3.0f) - center), 0.0f) << "triangle " << i / 3 << " faces inwards";
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(norm(normalOf(out[i + std::size_t(k)]) - face), 0.0f, 1e-6f) << "triangle " << i / 3;
      EXPECT_TRUE(hasColor(out[i + std::size_t(k)], kSurfaceColor));
    }
  }
}

// Two outer triangles folded by 20 degrees share a smooth normal along their
// common edge; a crack triangle beside them stays flat and orange, and does
// not bend their normals.
TEST(RenderSurface, SmoothAcrossAShallowFoldFlatOnCracks) {
  const float fold = 20.0f * 3.14159265f / 180.0f;
  const std::vector<Vec3f> pos = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -std::cos(fold), std::sin(fold)},
                                  {1.5f, 0.5f, -1.0f}};
  BoundarySurface s;
  s.triangles = {{0, 1, 2}, {1, 0, 3}, {1, 4, 2}};
  s.tags = {FaceTag::Surface, FaceTag::Surface, FaceTag::Crack};
  s.piece = {0, 0, 0};
  s.ownerTet = {0, 0, 0};
  SurfaceScratch scratch;
  std::vector<DrawVertex> out;
  surfaceVertices(pos, s, SurfaceStyle{}, scratch, out);
  const Vec3f n0 = normalized(cross(pos[1] - pos[0], pos[2] - pos[0]));
  const Vec3f n1 = normalized(cross(pos[0] - pos[1], pos[3] - pos[1]));
  const Vec3f shared = normalized(n0 + n1);  // equal areas, so equal weights
  EXPECT_NEAR(norm(normalOf(out[0]) - shared), 0.0f, 1e-5f);  // vertex 0 of triangle 0
  EXPECT_NEAR(norm(normalOf(out[1]) - shared), 0.0f, 1e-5f);  // vertex 1
  EXPECT_NEAR(norm(normalOf(out[2]) - n0), 0.0f, 1e-5f);      // vertex 2: only triangle 0 is smooth there
  const Vec3f crack = normalized(cross(pos[4] - pos[1], pos[2] - pos[1]));
  for (int k = 6; k < 9; ++k) {
    EXPECT_NEAR(norm(normalOf(out[std::size_t(k)]) - crack), 0.0f, 1e-6f);
    EXPECT_TRUE(hasColor(out[std::size_t(k)], kCrackColor));
  }
  // Folded past the crease angle, the two no longer share.
  SurfaceStyle sharp;
  sharp.creaseDegrees = 10.0f;
  surfaceVertices(pos, s, sharp, scratch, out);
  EXPECT_NEAR(norm(normalOf(out[0]) - n0), 0.0f, 1e-5f);
  // Piece colours for the outer faces; the crack keeps its colour.
  SurfaceStyle pieces;
  pieces.pieceColors = true;
  s.piece = {3, 3, 3};
  surfaceVertices(pos, s, pieces, scratch, out);
  EXPECT_TRUE(hasColor(out[0], pieceColor(3)));
  EXPECT_TRUE(hasColor(out[6], kCrackColor));
}

}  // namespace
}  // namespace csmfrac::render
