// countSurfaceEdges and surfaceEdgeProblem: the closedness check TetGen's
// input goes through, and what `csmfrac mesh info` prints.
#include <gtest/gtest.h>

#include <vector>

#include "csmfrac/mesh_io.hpp"
#include "io/io_test_support.hpp"

namespace csmfrac {
namespace {

using test::cubeSurface;

// The unit cube's triangles without the two of face `face` (0..5).
std::vector<Tri> cubeWithoutFace(int face) {
  std::vector<Tri> triangles = cubeSurface().triangles;
  triangles.erase(triangles.begin() + 2 * face, triangles.begin() + 2 * face + 2);
  return triangles;
}

TEST(SurfaceEdges, AClosedCubeHasEighteenEdgesAndNoProblem) {
  const SurfaceEdgeCounts counts = countSurfaceEdges(cubeSurface().triangles);
  EXPECT_EQ(counts.edges, 18u);  // 12 cube edges and 6 face diagonals
  EXPECT_EQ(counts.openEdges, 0u);
  EXPECT_EQ(counts.holes, 0u);
  EXPECT_EQ(counts.nonManifoldEdges, 0u);
  EXPECT_EQ(surfaceEdgeProblem(counts), "");
  // Winding does not matter: an edge is shared whichever way it runs.
  std::vector<Tri> flipped = cubeSurface().triangles;
  std::swap(flipped[3][1], flipped[3][2]);
  EXPECT_EQ(surfaceEdgeProblem(countSurfaceEdges(flipped)), "");
  EXPECT_FALSE(isClosedOriented(flipped));
}

TEST(SurfaceEdges, OpenEdgesAreCountedAndGroupedIntoHoles) {
  SurfaceEdgeCounts counts = countSurfaceEdges(cubeWithoutFace(0));
  EXPECT_EQ(counts.edges, 17u);  // the face's diagonal went with it
  EXPECT_EQ(counts.openEdges, 4u);
  EXPECT_EQ(counts.holes, 1u);
  EXPECT_EQ(surfaceEdgeProblem(counts), "not closed: 4 open edges in 1 hole");

  // Two opposite faces (x = 0 and x = 1) removed: a tube, two holes.
  std::vector<Tri> tube = cubeWithoutFace(1);
  tube.erase(tube.begin(), tube.begin() + 2);
  counts = countSurfaceEdges(tube);
  EXPECT_EQ(counts.openEdges, 8u);
  EXPECT_EQ(counts.holes, 2u);
  EXPECT_EQ(surfaceEdgeProblem(counts), "not closed: 8 open edges in 2 holes");

  // One triangle alone: 3 open edges around 1 hole.
  EXPECT_EQ(surfaceEdgeProblem(countSurfaceEdges({{0, 1, 2}})), "not closed: 3 open edges in 1 hole");
}

TEST(SurfaceEdges, EdgesOfMoreThanTwoFacesAreNonManifold) {
  // A fin on the cube's edge 0-1: that edge is shared by three triangles,
  // and the fin's two other edges are open.
  std::vector<Tri> finned = cubeSurface().triangles;
  finned.push_back({0, 1, 8});
  SurfaceEdgeCounts counts = countSurfaceEdges(finned);
  EXPECT_EQ(counts.nonManifoldEdges, 1u);
  EXPECT_EQ(counts.openEdges, 2u);
  EXPECT_EQ(counts.holes, 1u);
  EXPECT_EQ(surfaceEdgeProblem(counts),
            "not closed: 2 open edges in 1 hole, and not manifold: 1 edge shared by more than two faces");

  // A triangle listed twice: its three edges are each used three times.
  std::vector<Tri> doubled = cubeSurface().triangles;
  doubled.push_back(doubled[0]);
  counts = countSurfaceEdges(doubled);
  EXPECT_EQ(counts.openEdges, 0u);
  EXPECT_EQ(counts.nonManifoldEdges, 3u);
  EXPECT_EQ(surfaceEdgeProblem(counts), "not manifold: 3 edges shared by more than two faces");

  SurfaceEdgeCounts one;
  one.openEdges = 1;
  one.holes = 1;
  EXPECT_EQ(surfaceEdgeProblem(one), "not closed: 1 open edge in 1 hole");
}

}  // namespace
}  // namespace csmfrac
