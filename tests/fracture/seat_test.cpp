// Seating (CutOptions::seat): a vertex next to the crack plane moves onto
// it instead of its edges being split. Exact counts on a grid, the fixed
// vertices left alone, and on random cuts of cube494 the outer shape and
// the rest volume kept exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "fracture/cut_test_support.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "fracture/topology_change.hpp"
#include "mesh/adjacency.hpp"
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
  for (uint32_t v = 0; v < fixed.size(); ++v) {
    if (fixed[v]) {
      EXPECT_EQ(mesh.restPos[v], before[v]) << "vertex " << v;
    }
  }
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

// With the outer surface kept (an input with texture coordinates: a vertex
// moved within a side could leave the input triangle its UVs come from),
// only the inside of the layer is seated: 3 x 3 of its 25 vertices.
TEST(Seat, TheOuterSurfaceCanBeLeftAlone) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  CutOptions options = seated();
  options.seatOuterSurface = false;
  CutResult cut = cutMesh(mesh, {{0, 0.55, 0}, {0, 1, 0}}, allValidTets(mesh), options);
  EXPECT_EQ(cut.seatedVertices.size(), 9u);
  for (uint32_t v : cut.seatedVertices)
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(mesh.restPos[v][k], 0.0f) << "vertex " << v;
      EXPECT_LT(mesh.restPos[v][k], 1.0f) << "vertex " << v;
    }
}

TEST(Seat, AWorldFromAnInputWithUvsKeepsItsOuterSurface) {
  const Scene textured = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/textured_bar.json");
  EXPECT_FALSE(makeSceneWorld(textured).settings().fracture.seatOuterSurface);
  const Scene plain = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/stress/bar_tetgen_coarse.json");
  EXPECT_TRUE(makeSceneWorld(plain).settings().fracture.seatOuterSurface);
}

// A cut that seats but keeps no crack face (here every face would cut off
// a crumb) is undone: positions, velocities and rest volumes as before.
TEST(Seat, ACutThatKeepsNoCrackFaceMovesNothing) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  Csr vertexTets = buildVertexTets(mesh);
  const std::vector<Vec3f> rest = mesh.restPos, pos = mesh.pos;
  const std::vector<double> volumes = mesh.tetRestVolume;
  CutOptions options = seated();
  options.vertexTets = &vertexTets;
  const TopologyChange change =
      cutRegion(mesh, vertexTets, {{0, 0.55, 0}, {0, 1, 0}}, allValidTets(mesh), options, FaceFallback::Follow, 1e9);
  EXPECT_TRUE(change.cut.crackFaces.empty());
  EXPECT_TRUE(change.cut.seatedVertices.empty());
  EXPECT_TRUE(change.empty());
  EXPECT_EQ(mesh.restPos, rest);
  EXPECT_EQ(mesh.pos, pos);
  EXPECT_EQ(mesh.tetRestVolume, volumes);
}

// A crack of one face inside the mesh (the region is the two tets that
// share it) copies no vertex: each of its corners stays joined round the
// face's edges, so it opens nothing. separateCut drops it, and undoes the
// seats of the vertices it moved onto the plane (before, such a crack was
// logged as a fracture event every time its cluster came off cooldown:
// 11 of three_point_bend's 19 events).
TEST(Seat, ACrackThatCopiesNoVertexIsDropped) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  Csr vertexTets = buildVertexTets(mesh);
  // An inner face on y = 0.5 and the two tets holding it.
  std::vector<uint32_t> region;
  for (uint32_t t = 0; t < mesh.tetCount() && region.empty(); ++t) {
    const Tet& a = mesh.tets[t];
    int onLayer = 0;
    bool inner = true;
    for (uint32_t v : a) {
      const Vec3f& x = mesh.restPos[v];
      onLayer += std::abs(x.y - 0.5f) < 1e-6f;
      inner = inner && x.x > 0.2f && x.x < 0.8f && x.z > 0.2f && x.z < 0.8f;
    }
    if (onLayer != 3 || !inner) continue;
    for (uint32_t u = 0; u < mesh.tetCount(); ++u) {
      int shared = 0;
      for (uint32_t v : mesh.tets[u]) shared += std::count(a.begin(), a.end(), v) > 0 ? 1 : 0;
      if (u != t && shared == 3) region = {std::min(t, u), std::max(t, u)};
    }
  }
  ASSERT_EQ(region.size(), 2u);
  const TetMesh before = mesh;
  CutOptions options = seated();
  options.vertexTets = &vertexTets;
  TopologyChange change =
      cutRegion(mesh, vertexTets, {{0, 0.52, 0}, {0, 1, 0}}, region, options, FaceFallback::Follow, 0.0);
  ASSERT_EQ(change.cut.crackFaces.size(), 1u);  // the three corners seated onto y = 0.52
  EXPECT_EQ(change.cut.seatedVertices.size(), 3u);
  EXPECT_FALSE(change.empty());
  separateCut(mesh, vertexTets, change);
  EXPECT_TRUE(change.separation.copies.empty());
  EXPECT_TRUE(change.cut.crackFaces.empty());
  EXPECT_TRUE(change.cut.seatedVertices.empty());
  EXPECT_TRUE(change.empty());
  // The mesh is as it was, tags included.
  EXPECT_EQ(mesh.vertexCount(), before.vertexCount());
  EXPECT_EQ(mesh.tets, before.tets);
  EXPECT_EQ(mesh.restPos, before.restPos);
  EXPECT_EQ(mesh.pos, before.pos);
  EXPECT_EQ(mesh.vel, before.vel);
  EXPECT_EQ(mesh.tetRestVolume, before.tetRestVolume);
  EXPECT_EQ(mesh.faceTag, before.faceTag);
}

// On an L-shaped block the re-entrant crease is where a move that stays in
// one side's plane, and keeps the volume, can still leave the surface: the
// plane x = 1.05 cuts the edges from the crease (x = y = 1) along y = 1 a
// fifth of the way; the vertices on the crease stay, those beside it move,
// and every outer face stays on the L's surface.
bool onLSurface(const Vec3f& p) {
  auto at = [](float a, float b) { return std::abs(a - b) <= 1e-6f; };
  if (p.x > 1.0f + 1e-6f && p.y > 1.0f + 1e-6f) return false;  // inside the removed quadrant
  return at(p.x, 0) || at(p.y, 0) || at(p.z, 0) || at(p.z, 1) || (at(p.x, 2) && p.y <= 1.0f + 1e-6f) ||
         (at(p.y, 2) && p.x <= 1.0f + 1e-6f) || (at(p.x, 1) && p.y >= 1.0f - 1e-6f) ||
         (at(p.y, 1) && p.x >= 1.0f - 1e-6f);
}

TEST(Seat, ACutBesideAReentrantCreaseKeepsTheSurface) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {2, 2, 1}, 8, 8, 4);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    Vec3d c{};
    for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v].cast<double>() * 0.25;
    if (c.x > 1.0 && c.y > 1.0) mesh.tetValid[t] = 0;
  }
  computeRestVolumesAndMasses(mesh, 1000.0);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  CutResult cut = cutMesh(mesh, {{1.05, 0, 0}, {1, 0, 0}}, allValidTets(mesh), seated());
  EXPECT_EQ(cut.seatedVertices.size(), 20u);  // the x = 1 layer below the crease, not on it
  const BoundarySurface surface = extractBoundary(mesh);
  std::size_t off = 0;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i)
    if (surface.tags[i] == FaceTag::Surface)
      for (uint32_t v : surface.triangles[i]) off += !onLSurface(mesh.restPos[v]);
  EXPECT_EQ(off, 0u) << "outer-face corners off the L's surface";
  separateAlongCrack(mesh, cut.crackFaces);
  expectInvariants(mesh, v0, m0, 1000.0, "beside the crease");
}

}  // namespace
}  // namespace csmfrac
