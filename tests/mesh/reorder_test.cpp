// The Morton reorder: a renumbering (the same points, the same tets with
// their orientation), which puts a scrambled mesh back in spatial order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <set>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

// A grid box with its vertices numbered at random (as a mesh file may be).
RawTetMesh scrambledGrid(std::vector<uint32_t>* scrambledId = nullptr) {
  RawTetMesh raw = makeGridBox({0, 0, 0}, {2, 1, 1}, 12, 6, 6);
  std::vector<uint32_t> id(raw.points.size());
  std::iota(id.begin(), id.end(), 0u);
  std::shuffle(id.begin(), id.end(), std::mt19937(5));
  std::vector<Vec3d> points(raw.points.size());
  for (std::size_t v = 0; v < id.size(); ++v) points[id[v]] = raw.points[v];
  raw.points = points;
  for (Tet& t : raw.tets)
    for (uint32_t& v : t) v = id[v];
  if (scrambledId) *scrambledId = id;
  return raw;
}

// Mean |a - b| over the tets' edges: small when neighbours have near ids.
double meanIdGap(const RawTetMesh& raw) {
  double sum = 0.0;
  for (const Tet& t : raw.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) sum += std::abs(double(t[a]) - double(t[b]));
  return sum / (6.0 * double(raw.tets.size()));
}

TEST(MeshReorder, RenumbersWithoutChangingTheMesh) {
  const RawTetMesh before = scrambledGrid();
  RawTetMesh after = before;
  const std::vector<uint32_t> newId = reorderMorton(after);
  ASSERT_EQ(newId.size(), before.points.size());
  ASSERT_EQ(after.points.size(), before.points.size());
  ASSERT_EQ(after.tets.size(), before.tets.size());
  // A bijection, and every point moved to its new id.
  EXPECT_EQ(std::set<uint32_t>(newId.begin(), newId.end()).size(), newId.size());
  for (std::size_t v = 0; v < newId.size(); ++v) ASSERT_EQ(after.points[newId[v]], before.points[v]) << v;
  // The same tets, corner for corner (so with their orientation).
  std::multiset<Tet> expected, got(after.tets.begin(), after.tets.end());
  for (const Tet& t : before.tets) expected.insert({newId[t[0]], newId[t[1]], newId[t[2]], newId[t[3]]});
  EXPECT_EQ(got, expected);
  // Tets in the order of their smallest vertex.
  for (std::size_t t = 1; t < after.tets.size(); ++t)
    ASSERT_LE(*std::min_element(after.tets[t - 1].begin(), after.tets[t - 1].end()),
              *std::min_element(after.tets[t].begin(), after.tets[t].end()));
  EXPECT_EQ(after.tetLine.size(), after.tets.size());

  const double gapBefore = meanIdGap(before), gapAfter = meanIdGap(after);
  test::measured("mean id gap along edges, scrambled", gapBefore);
  test::measured("mean id gap along edges, Morton", gapAfter);
  EXPECT_LT(gapAfter, 0.3 * gapBefore);  // measured 42 against 212
}

TEST(MeshReorder, LeavesAMeshBuildTetMeshRefusesAsItIs) {
  RawTetMesh bad = makeGridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  bad.points[3].x = std::nan("");
  const RawTetMesh copy = bad;
  EXPECT_TRUE(reorderMorton(bad).empty());
  EXPECT_EQ(bad.tets, copy.tets);
  RawTetMesh outOfRange = makeGridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  outOfRange.tets[0][2] = uint32_t(outOfRange.points.size());
  EXPECT_TRUE(reorderMorton(outOfRange).empty());
  EXPECT_EQ(outOfRange.tets[0][2], uint32_t(outOfRange.points.size()));
}

TEST(MeshReorder, LeavesADegenerateExtentAsItIs) {
  RawTetMesh tiny = makeGridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  for (Vec3d& p : tiny.points) p = p * 1e-310;  // the extent is a denormal double
  const RawTetMesh copy = tiny;
  EXPECT_TRUE(reorderMorton(tiny).empty());
  EXPECT_EQ(tiny.points, copy.points);
  RawTetMesh one{{{1, 2, 3}}, {}, {}, "one point"};
  EXPECT_TRUE(reorderMorton(one).empty());
}

// A mesh file with a fault: with mesh.reorder the error still names the
// tet by the file's numbering and line, as without it.
TEST(MeshReorder, ErrorsNameTheSourcesNumbering) {
  const std::string dir = ::testing::TempDir() + "/csmfrac_reorder_errors";
  std::filesystem::create_directories(dir);
  {
    std::ofstream node(dir + "/bad.node");
    node << "6 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 5 5 5\n5 -3 2 7\n";
    std::ofstream ele(dir + "/bad.ele");
    ele << "3 4 0\n0 4 5 2 1\n1 0 1 2 3\n2 0 1 2 3\n";  // tet 2 repeats tet 1
  }
  auto message = [&](const char* reorder) {
    const std::string text = std::string(R"({"mesh": {"file": "bad.node", "reorder": ")") + reorder + R"("}})";
    try {
      (void)makeSceneWorld(parseScene(text, dir + "/s.json", dir));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string plain = message("none");
  EXPECT_NE(plain, "no error");
  EXPECT_EQ(message("morton"), plain);
}

// mesh.reorder in a scene: the handle that selects a vertex id (in the
// source's numbering) still holds the same point of the object.
TEST(MeshReorder, SceneVertexIdsKeepTheirPoint) {
  auto text = [](const char* reorder) {
    return std::string(R"({"mesh": {"generator": "grid_box", "cells": [6, 3, 3], "size": [2, 1, 1], "reorder": ")") +
           reorder + R"("}, "frames": 2, "fracture": {"enabled": false},
      "handles": [{"type": "fixed", "select": {"ids": [5, 40]}}]})";
  };
  const Scene plainScene = parseScene(text("none"), "s.json", "");
  const Scene scene = parseScene(text("morton"), "s.json", "");
  ASSERT_TRUE(scene.mesh.reorderMorton);
  ASSERT_FALSE(plainScene.mesh.reorderMorton);
  const RawTetMesh plain = loadSceneMesh(plainScene);
  std::vector<uint32_t> newIds;
  const RawTetMesh reordered = loadSceneMesh(scene, &newIds);
  ASSERT_EQ(newIds.size(), plain.points.size());
  EXPECT_NE(reordered.points, plain.points);  // something was renumbered
  const WorldSettings settings = sceneWorldSettings(scene, newIds);
  World world(buildTetMesh(reordered, 1000.0), settings);
  ASSERT_EQ(world.handleVertices()[0].size(), 2u);
  std::set<std::array<float, 3>> held, expected;
  for (uint32_t v : world.handleVertices()[0]) held.insert({world.restPositions()[v].x, world.restPositions()[v].y, world.restPositions()[v].z});
  for (uint32_t v : {5u, 40u}) expected.insert({float(plain.points[v].x), float(plain.points[v].y), float(plain.points[v].z)});
  EXPECT_EQ(held, expected);
}

}  // namespace
}  // namespace csmfrac
