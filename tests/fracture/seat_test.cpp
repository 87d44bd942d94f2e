// Seating (CutOptions::seat): a vertex next to the crack plane moves onto
// it instead of its edges being split. Exact counts on a grid, the fixed
// vertices left alone, and on random cuts of cube494 the outer shape and
// the rest volume kept exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "csmfrac/mesh_io.hpp"
#include "fracture/cut_test_support.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::allValidTets;
using test::expectInvariants;
using test::tetsNear;

CutOptions seated(double seat = 0.45) {
  CutOptions options;
  options.seat = seat;
  return options;
}

// y = 0.55 on a 4x4x4 grid of the unit cube (layers 0.25 apart) cuts every
// edge up from the layer y = 0.5 a fifth of the way along. Seated, that
// layer's 25 vertices move up onto the plane (those on a side along it, on
// an edge of the cube along that edge) and no edge is split; the crack is
// the flat section, 32 triangles.
TEST(Seat, APlaneNearAGridLayerMovesTheLayerOntoIt) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  const std::size_t tets = mesh.validTetCount(), vertices = mesh.vertexCount();
  const CutPlane plane{{0, 0.55, 0}, {0, 1, 0}};
  CutResult cut = cutMesh(mesh, plane, allValidTets(mesh), seated());
  EXPECT_EQ(cut.seatedVertices.size(), 25u);
  EXPECT_EQ(cut.splitEdges, 0u);
  EXPECT_EQ(mesh.validTetCount(), tets);
  EXPECT_EQ(mesh.vertexCount(), vertices);
  ASSERT_EQ(cut.crackFaces.size(), 32u);
  for (const Tri& f : cut.crackFaces)
    for (uint32_t v : f) EXPECT_FLOAT_EQ(mesh.restPos[v].y, 0.55f) << "vertex " << v;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    EXPECT_EQ(mesh.pos[v], mesh.restPos[v]) << "vertex " << v;  // undeformed: moved alike now and at rest
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(mesh.restPos[v][k], 0.0f);
      EXPECT_LE(mesh.restPos[v][k], 1.0f);
    }
  }
  EXPECT_NEAR(totalRestVolume(mesh), v0, 1e-12 * v0);
  separateAlongCrack(mesh, cut.crackFaces);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, 2u);
  expectInvariants(mesh, v0, m0, 1000.0, "seated grid");

  // Without seating the same plane splits every crossing edge.
  TetMesh split = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  CutResult plain = cutMesh(split, plane, allValidTets(split), CutOptions{});
  EXPECT_TRUE(plain.seatedVertices.empty());
  EXPECT_GT(plain.splitEdges, 0u);
  EXPECT_GT(split.validTetCount(), tets);
}

// A held vertex (its rest position is its handle's target) never moves:
// the edges at it are split instead.
TEST(Seat, FixedVerticesStayAndTheirEdgesAreSplit) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::vector<uint8_t> fixed(mesh.vertexCount(), 0);
  std::size_t held = 0;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.restPos[v].x == 0.0f && mesh.restPos[v].y == 0.5f) fixed[v] = 1, ++held;
  ASSERT_EQ(held, 5u);
  const std::vector<Vec3f> before = mesh.restPos;
  CutOptions options = seated();
  options.fixedVertices = &fixed;
  CutResult cut = cutMesh(mesh, {{0, 0.55, 0}, {0, 1, 0}}, allValidTets(mesh), options);
  EXPECT_EQ(cut.seatedVertices.size(), 20u);
  EXPECT_GT(cut.splitEdges, 0u);
  for (uint32_t v = 0; v < fixed.size(); ++v)
    if (fixed[v]) EXPECT_EQ(mesh.restPos[v], before[v]) << "vertex " << v;
  for (uint32_t v : cut.seatedVertices) EXPECT_FALSE(fixed[v]) << "vertex " << v;
  separateAlongCrack(mesh, cut.crackFaces);
  expectInvariants(mesh, v0, m0, 1000.0, "fixed vertices");
}

// Random planes through cube494: every seated vertex that lay on a side of
// the cube still lies on it, nothing leaves the cube, and the rest volume
// is kept to rounding (1e-9, which the splits spend), cut after cut.
TEST(Seat, RandomCutsOfCube494KeepTheShapeAndTheVolume) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  TetMesh mesh = buildTetMesh(readTetGen(test::cube494Path()), 1000.0);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::size_t seatedTotal = 0, onSides = 0;
  for (int k = 0; k < 60; ++k) {
    const Vec3d point{u(rng), u(rng), u(rng)};
    const Vec3d normal = normalized(Vec3d{g(rng), g(rng), g(rng)});
    const std::vector<Vec3f> before = mesh.restPos;
    CutResult cut = cutMesh(mesh, {point, normal}, tetsNear(mesh, point, 0.15), seated());
    seatedTotal += cut.seatedVertices.size();
    const std::string label = "cut " + std::to_string(k);
    for (uint32_t v : cut.seatedVertices) {
      EXPECT_NEAR(dot(mesh.restPos[v].cast<double>() - point, normal), 0.0, 1e-6) << label << " vertex " << v;
      for (int a = 0; a < 3; ++a) {
        if (before[v][a] != 0.0f && before[v][a] != 1.0f) continue;
        ++onSides;
        EXPECT_EQ(mesh.restPos[v][a], before[v][a]) << label << " vertex " << v << " left its side";
      }
    }
    EXPECT_NEAR(totalRestVolume(mesh), v0, 1e-9 * v0) << label;  // splits round their new vertices to float
    separateAlongCrack(mesh, cut.crackFaces);
    expectInvariants(mesh, v0, m0, 1000.0, label);
    if (HasFailure()) break;
  }
  test::measured("seated_vertices", double(seatedTotal));
  EXPECT_GT(seatedTotal, 100u);
  EXPECT_GT(onSides, 10u);  // sides are seated on too, not only the inside
}

}  // namespace
}  // namespace csmfrac
