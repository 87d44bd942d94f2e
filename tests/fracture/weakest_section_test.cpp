// The section of a piece by a plane (sectionArea) and the weakest section
// near a starting crack (weakestSection): exact areas on grids, a plane in
// a node layer counted once, a crack region's section stopping at a gap,
// and a plane moved to a notch's section and no further.
#include <gtest/gtest.h>

#include <vector>

#include "fracture/weakest_section.hpp"
#include "mesh/adjacency.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

std::vector<uint32_t> allTets(const TetMesh& mesh) {
  std::vector<uint32_t> tets;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) tets.push_back(t);
  return tets;
}

// Drops the tets whose rest centroid lies in the box [lo, hi].
void carve(TetMesh& mesh, const Vec3d& lo, const Vec3d& hi) {
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    Vec3d c{};
    for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v].cast<double>();
    c = c / 4.0;
    if (c.x > lo.x && c.y > lo.y && c.z > lo.z && c.x < hi.x && c.y < hi.y && c.z < hi.z) mesh.tetValid[t] = 0;
  }
}

TEST(Section, AcrossABarIsItsCrossSectionWhereverAndHoweverItCuts) {
  const TetMesh mesh = test::gridBox({0, 0, 0}, {2, 0.4, 0.3}, 10, 4, 3);
  const Csr vertexTets = buildVertexTets(mesh);
  const std::vector<uint32_t> seeds = allTets(mesh);
  std::vector<uint8_t> mark;
  for (double x : {0.33, 0.8, 1.0 /* a node layer */, 1.57})
    EXPECT_NEAR(sectionArea(mesh, vertexTets, seeds, {{x, 0.2, 0.15}, {1, 0, 0}}, mark), 0.12, 1e-6) << x;
  // Tilted 30 degrees about z: the section is 0.4 / cos 30 by 0.3.
  const double c = std::sqrt(3.0) / 2.0;
  EXPECT_NEAR(sectionArea(mesh, vertexTets, seeds, {{1.0, 0.2, 0.15}, {c, 0.5, 0}}, mark), 0.12 / c, 1e-6);
  // Off the mesh, or through none of the seeds: no section.
  EXPECT_TRUE(std::isinf(sectionArea(mesh, vertexTets, seeds, {{2.5, 0, 0}, {1, 0, 0}}, mark)));
  EXPECT_TRUE(std::isinf(sectionArea(mesh, vertexTets, std::vector<uint32_t>{0}, {{1.5, 0, 0}, {1, 0, 0}}, mark)));
  // In the end face: its tets touch the plane, and nothing crosses it.
  EXPECT_TRUE(std::isinf(sectionArea(mesh, vertexTets, seeds, {{2.0, 0, 0}, {1, 0, 0}}, mark)));
  for (uint8_t m : mark) ASSERT_EQ(m, 0);  // scratch left clean, on every return
}

// A gap through the whole height (no tet there joins the two sides) splits
// the plane y = 0.5 of a plate into two sections; seeds on one side see
// only theirs.
TEST(Section, StopsWhereNoTetJoinsTheMaterial) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {2, 1, 0.25}, 8, 4, 1);
  carve(mesh, {0.75, -1, -1}, {1.0, 2, 2});  // a slot, one cell wide
  const Csr vertexTets = buildVertexTets(mesh);
  std::vector<uint32_t> left;
  for (uint32_t t : allTets(mesh))
    if (mesh.restPos[mesh.tets[t][0]].x < 0.5f) left.push_back(t);
  std::vector<uint8_t> mark;
  const CutPlane plane{{0.1, 0.5, 0.1}, {0, 1, 0}};
  EXPECT_NEAR(sectionArea(mesh, vertexTets, allTets(mesh), plane, mark), 1.75 * 0.25, 1e-6);
  EXPECT_NEAR(sectionArea(mesh, vertexTets, left, plane, mark), 0.75 * 0.25, 1e-6);
}

// A bar 0.4 high with a notch cut into its top from x = 1.0 to 1.2, down to
// y = 0.2: a crack starting at x = 1.38 moves 0.2 back into the notch (its
// nearest plane there; the section widens again on both sides within
// reach), and one starting at 1.7 stays where it is (the notch is out of
// reach, and the end face at x = 2 is no neck). A uniform bar keeps every
// plane, a tilted one by its end too (its sections shrink towards the end
// face, but widen nowhere beyond). A notch section barely smaller than the
// unmoved one (under kSectionTie) is not worth a move.
TEST(Section, APlaneMovesIntoANeckWithinReachAndNowhereElse) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {2, 0.4, 0.3}, 20, 4, 3);
  const Csr uniformTets = buildVertexTets(mesh);
  const CutPlane start{{1.38, 0.3, 0.15}, {1, 0, 0}};
  EXPECT_EQ(weakestSection(mesh, uniformTets, allTets(mesh), start, 0.4, 8).point.x, start.point.x);
  const double c = std::sqrt(3.0) / 2.0;
  const CutPlane tilted{{0.15, 0.2, 0.15}, {c, 0.5, 0}};
  const CutPlane byTheEnd = weakestSection(mesh, uniformTets, allTets(mesh), tilted, 0.2, 4);
  EXPECT_EQ(byTheEnd.point.x, tilted.point.x);
  EXPECT_EQ(byTheEnd.point.y, tilted.point.y);

  carve(mesh, {1.0, 0.2, -1}, {1.2, 1, 2});
  const Csr vertexTets = buildVertexTets(mesh);
  const std::vector<uint32_t> seeds = allTets(mesh);
  const CutPlane moved = weakestSection(mesh, vertexTets, seeds, start, 0.4, 8);
  EXPECT_NEAR(moved.point.x, 1.18, 1e-9);
  EXPECT_EQ(moved.normal.x, 1.0);
  // The same reach in fewer, longer moves: the neck's one move, to 1.18, is
  // the longest, and the try past reach (1.13) is in the notch too, so
  // nothing tried shows the section widening again beyond it.
  EXPECT_EQ(weakestSection(mesh, vertexTets, seeds, start, 0.2, 4).point.x, 1.38);
  const CutPlane far{{1.7, 0.3, 0.15}, {1, 0, 0}};
  EXPECT_EQ(weakestSection(mesh, vertexTets, seeds, far, 0.4, 8).point.x, 1.7);

  // Two small dents in the top edge, 0.01 wide across z: at x = 1.2-1.3
  // 0.83% of the section, at 1.0-1.1 twice that. The nearer is within the
  // tie of the deeper but not over kSectionTie smaller than the unmoved
  // section, so the plane goes on to the deeper one.
  TetMesh dented = test::gridBox({0, 0, 0}, {2, 0.4, 0.3}, 20, 4, 30);
  carve(dented, {1.2, 0.3, -1}, {1.3, 1, 0.01});
  carve(dented, {1.0, 0.3, -1}, {1.1, 1, 0.02});
  const Csr dentedTets = buildVertexTets(dented);
  EXPECT_NEAR(weakestSection(dented, dentedTets, allTets(dented), start, 0.4, 8).point.x, 1.08, 1e-9);
}

}  // namespace
}  // namespace csmfrac
