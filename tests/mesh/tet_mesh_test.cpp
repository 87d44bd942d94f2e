// buildTetMesh validation: what a tet mesh must be before it is simulated.
#include <gtest/gtest.h>

#include <string>

#include "csmfrac/tet_mesh.hpp"
#include "io/io_test_support.hpp"

namespace csmfrac {
namespace {

RawTetMesh rawOf(std::vector<Vec3d> points, std::vector<Tet> tets) {
  RawTetMesh raw;
  raw.points = std::move(points);
  raw.tets = std::move(tets);
  raw.source = "m.ele";
  for (std::size_t i = 0; i < raw.tets.size(); ++i) raw.tetLine.push_back(i + 2);
  return raw;
}

std::string buildError(const RawTetMesh& raw) {
  return test::errorMessage([&] { buildTetMesh(raw); });
}

const std::vector<Vec3d> kPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 0.5}};

TEST(MeshBuild, TwoTetsAcrossAFaceAreClosedAndReoriented) {
  BuildReport report;
  // The second tet is listed inverted; it is flipped and counted.
  TetMesh mesh = buildTetMesh(rawOf({kPoints.begin(), kPoints.begin() + 5}, {{0, 1, 2, 3}, {0, 1, 2, 4}}), 2.0, &report);
  EXPECT_EQ(report.reorientedTets, 1u);
  EXPECT_EQ(report.unusedVertices, 0u);
  BoundarySurface surface = extractBoundary(mesh);
  EXPECT_EQ(surface.triangles.size(), 6u);
  EXPECT_TRUE(isClosedOriented(surface.triangles));
  EXPECT_NEAR(enclosedVolume(mesh.restPos, surface.triangles), 2.0 / 6.0, 1e-12);
  EXPECT_NEAR(totalMass(mesh), 2.0 * 2.0 / 6.0, 1e-6);
}

TEST(MeshBuild, ThirdTetOnAFaceIsRejected) {
  // (0,1,2) is shared by tets 0 and 1 from opposite sides, then by tet 2.
  EXPECT_EQ(buildError(rawOf(kPoints, {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}})),
            "m.ele:4: tet 2 is the third tet on face (0, 1, 2) (a face joins at most two)");
}

TEST(MeshBuild, OverlappingTetsOnOneSideOfAFaceAreRejected) {
  // Both tets have their fourth vertex above the face (0,1,2).
  EXPECT_EQ(buildError(rawOf(kPoints, {{0, 1, 2, 3}, {0, 1, 2, 5}})),
            "m.ele:3: tet 1 overlaps tet 0: both lie on the same side of their shared face (0, 1, 2)");
}

TEST(MeshBuild, CoordinatesBeyondFloatRangeAreRejected) {
  std::vector<Vec3d> points = {{0, 0, 0}, {1e39, 0, 0}, {0, 1e39, 0}, {0, 0, 1e39}};
  EXPECT_EQ(buildError(rawOf(points, {{0, 1, 2, 3}})),
            "m.ele: vertex 1 has a coordinate beyond single-precision range (x = 1e+39)");
  // Checked before the tets: with an infinite corner the tet read as degenerate (volume -inf).
  std::vector<Vec3d> far = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -4e38}};
  EXPECT_EQ(buildError(rawOf(far, {{0, 1, 2, 3}})),
            "m.ele: vertex 3 has a coordinate beyond single-precision range (z = -4e+38)");
}

TEST(MeshBuild, NamedErrorsForIndexRepeatDuplicateAndFlatTets) {
  EXPECT_EQ(buildError(rawOf(kPoints, {{0, 1, 2, 9}})),
            "m.ele:2: tet 0 references vertex 9 but the mesh has 6 vertices");
  EXPECT_EQ(buildError(rawOf(kPoints, {{0, 1, 1, 3}})), "m.ele:2: tet 0 repeats a vertex (degenerate)");
  EXPECT_EQ(buildError(rawOf(kPoints, {{0, 1, 2, 3}, {3, 2, 1, 0}})), "m.ele:3: tet 1 duplicates an earlier tet");
  std::vector<Vec3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_EQ(buildError(rawOf(flat, {{0, 1, 2, 3}})), "m.ele:2: tet 0 is degenerate (volume 0)");
  EXPECT_EQ(buildError(rawOf({}, {})), "m.ele: mesh has no vertices");
  EXPECT_EQ(buildError(rawOf(kPoints, {})), "m.ele: mesh has no tetrahedra");
}

}  // namespace
}  // namespace csmfrac
