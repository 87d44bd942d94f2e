#include "csmfrac/mesh_io.hpp"
#include "io/io_test_support.hpp"

namespace csmfrac {
namespace {

const std::string kCube494 = std::string(CSMFRAC_SOURCE_DIR) + "/data/cube494";

TEST(IoCube494, LoadsWithExactCountsUnitVolumeAndClosedBoundary) {
  const RawTetMesh raw = readTetGen(kCube494);
  EXPECT_EQ(raw.points.size(), 495u);
  EXPECT_EQ(raw.tets.size(), 1944u);
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 1000.0, &report);
  EXPECT_EQ(report.reorientedTets, 0u);
  EXPECT_EQ(report.unusedVertices, 0u);
  test::expectConsistentMesh(mesh, 1000.0, 1.0, 1e-6);
  for (const Vec3f& p : mesh.restPos) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], 0.0f);
      EXPECT_LE(p[a], 1.0f);
    }
  }
}

// data/README.md says how the files were made; this holds it to that.
TEST(IoCube494, MatchesItsRecipe) {
  const TetMesh made = buildTetMesh(makeTetGenBox({0, 0, 0}, {1, 1, 1}, "pq1.076a0.00249"));
  const TetMesh stored = buildTetMesh(readTetGen(kCube494 + ".node"));
  EXPECT_EQ(made.restPos, stored.restPos);
  EXPECT_EQ(made.tets, stored.tets);
}

}  // namespace
}  // namespace csmfrac
