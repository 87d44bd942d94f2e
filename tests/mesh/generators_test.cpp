#include <cmath>

#include "csmfrac/mesh_io.hpp"
#include "io/io_test_support.hpp"

namespace csmfrac {
namespace {

using ::testing::HasSubstr;
using test::errorMessage;
using test::expectConsistentMesh;

double distance(const Vec3d& a, const Vec3d& b) { return norm(a - b); }

TEST(Generators, SingleTetIsRegularStandsOnItsBaseAndIsPositive) {
  const double edge = 0.7;
  const RawTetMesh raw = makeSingleTet(edge);
  ASSERT_EQ(raw.points.size(), 4u);
  ASSERT_EQ(raw.tets.size(), 1u);
  ASSERT_EQ(raw.tetLine.size(), 1u);
  for (int a = 0; a < 4; ++a) {
    for (int b = a + 1; b < 4; ++b) EXPECT_NEAR(distance(raw.points[a], raw.points[b]), edge, 1e-12);
  }
  for (int v = 0; v < 3; ++v) EXPECT_EQ(raw.points[v].y, 0.0);
  EXPECT_NEAR(raw.points[3].y, edge * std::sqrt(2.0 / 3.0), 1e-12);
  const Tet& t = raw.tets[0];
  const double volume = edge * edge * edge / (6.0 * std::sqrt(2.0));
  EXPECT_NEAR(signedTetVolume(raw.points[t[0]], raw.points[t[1]], raw.points[t[2]], raw.points[t[3]]), volume, 1e-12);

  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 3.0, &report);
  EXPECT_EQ(report.reorientedTets, 0u);
  EXPECT_EQ(mesh.vertexCount(), 4u);
  EXPECT_EQ(mesh.tetCount(), 1u);
  expectConsistentMesh(mesh, 3.0, volume);
  EXPECT_EQ(extractBoundary(mesh).triangles.size(), 4u);
}

TEST(Generators, GridBoxHasExactCountsAndIsConforming) {
  const Vec3d origin{-1.0, 0.5, 2.0};
  const Vec3d size{2.0, 3.0, 1.5};
  const RawTetMesh raw = makeGridBox(origin, size, 2, 3, 4);
  EXPECT_EQ(raw.points.size(), 3u * 4u * 5u);
  EXPECT_EQ(raw.tets.size(), 144u);
  EXPECT_EQ(raw.tetLine.size(), 144u);
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 0.8, &report);
  EXPECT_EQ(report.reorientedTets, 0u);
  EXPECT_EQ(report.unusedVertices, 0u);
  expectConsistentMesh(mesh, 0.8, 2.0 * 3.0 * 1.5, 1e-9);
  // Conforming: only the outer faces are unshared, two triangles per cell face
  // on the skin: 2 * 2 * (2*3 + 3*4 + 2*4).
  EXPECT_EQ(extractBoundary(mesh).triangles.size(), 104u);
  // Every cell is split into tets of equal volume.
  const double cellTet = (1.0 * 1.0 * 0.375) / 6.0;
  for (double v : mesh.tetRestVolume) EXPECT_NEAR(v, cellTet, 1e-7);
}

TEST(Generators, GridBoxSpansOriginToOriginPlusSizeExactly) {
  const Vec3d origin{0.1, 0.2, 0.3};
  const Vec3d size{0.7, 1.1, 1.3};
  const RawTetMesh raw = makeGridBox(origin, size, 3, 7, 5);
  Vec3d lo = raw.points[0], hi = raw.points[0];
  for (const Vec3d& p : raw.points) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  EXPECT_EQ(lo, origin);
  EXPECT_EQ(hi, origin + size);
  expectConsistentMesh(buildTetMesh(raw), 1.0, 0.7 * 1.1 * 1.3, 1e-6);
}

TEST(Generators, TetGenBoxFillsTheBox) {
  const Vec3d origin{1.0, -2.0, 0.5};
  const Vec3d size{2.0, 1.0, 0.5};
  const RawTetMesh raw = makeTetGenBox(origin, size, "pq1.414a0.01");
  EXPECT_GT(raw.tets.size(), 100u);
  EXPECT_EQ(raw.tetLine.size(), raw.tets.size());
  for (const Vec3d& p : raw.points) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], origin[a]);
      EXPECT_LE(p[a], origin[a] + size[a]);
    }
  }
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 2.0, &report);
  EXPECT_EQ(report.reorientedTets, 0u);
  expectConsistentMesh(mesh, 2.0, 1.0, 1e-6);
}

TEST(Generators, TetGenBoxIsDeterministic) {
  const RawTetMesh a = makeTetGenBox({0, 0, 0}, {1, 1, 1}, "pq1.414a0.05");
  const RawTetMesh b = makeTetGenBox({0, 0, 0}, {1, 1, 1}, "pq1.414a0.05");
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.tets, b.tets);
}

TEST(Generators, RejectBadArguments) {
  ErrorKind kind{};
  EXPECT_THAT(errorMessage([] { makeSingleTet(0.0); }, &kind), HasSubstr("makeSingleTet: edge length must be"));
  EXPECT_EQ(kind, ErrorKind::Usage);
  EXPECT_THAT(errorMessage([] { makeGridBox({0, 0, 0}, {1, 1, 1}, 0, 1, 1); }),
              HasSubstr("makeGridBox: cell counts must be at least 1"));
  EXPECT_THAT(errorMessage([] { makeGridBox({0, 0, 0}, {1, -1, 1}, 1, 1, 1); }),
              HasSubstr("makeGridBox: box size must be finite and positive"));
  EXPECT_THAT(errorMessage([] { makeTetGenBox({0, 0, 0}, {1, 1, NAN}, "pq"); }),
              HasSubstr("makeTetGenBox: box size must be finite and positive"));
}

// 6e9 tets would overflow the 32-bit tet indices and reserve ~96 GB; the
// limit is checked before anything is allocated.
TEST(Generators, GridBoxRejectsMoreThanTheTetLimit) {
  ErrorKind kind{};
  EXPECT_EQ(errorMessage([] { makeGridBox({0, 0, 0}, {1, 1, 1}, 1000, 1000, 1000); }, &kind),
            "makeGridBox: 1000x1000x1000 cells give 6000000000 tetrahedra (6 per cell), more than the limit of "
            "67108864");
  EXPECT_EQ(kind, ErrorKind::Usage);
  EXPECT_THAT(errorMessage([] { makeGridBox({0, 0, 0}, {1, 1, 1}, 2147483647, 2147483647, 2147483647); }),
              HasSubstr("more than the limit of 67108864"));
  // Just over the limit: 6 * 4096 * 2731 = 67,117,056.
  EXPECT_THAT(errorMessage([] { makeGridBox({0, 0, 0}, {1, 1, 1}, 4096, 2731, 1); }),
              HasSubstr("4096x2731x1 cells give 67117056 tetrahedra"));
}

}  // namespace
}  // namespace csmfrac
