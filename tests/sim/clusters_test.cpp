// Cluster construction (thesis §4.2): one cluster per vertex, made of the
// vertex and its exact 1-ring, with consistent weights, rest offsets and
// Aqq^-1, and the vertex -> slot index the Jacobi gather walks.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <set>
#include <vector>

#include "sim/clusters.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::toEigen;

// 1-ring from the tets directly, as a reference for buildOneRing.
std::vector<std::set<uint32_t>> bruteForceOneRing(const TetMesh& mesh) {
  std::vector<std::set<uint32_t>> ring(mesh.vertexCount());
  for (const Tet& t : mesh.tets)
    for (uint32_t a : t)
      for (uint32_t b : t)
        if (a != b) ring[a].insert(b);
  return ring;
}

class SimClusters : public ::testing::TestWithParam<WeightMode> {};

TEST_P(SimClusters, OnePerVertexWithExactOneRing) {
  const WeightMode mode = GetParam();
  TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 0.5, 0.75}, 4, 2, 3);
  Csr vertexTets = buildVertexTets(mesh);
  Csr ring = buildOneRing(mesh, vertexTets);
  ClusterSet cs = buildClusters(mesh, ring, mode);
  const std::vector<std::set<uint32_t>> reference = bruteForceOneRing(mesh);

  ASSERT_EQ(cs.size(), mesh.vertexCount());
  ASSERT_EQ(cs.validCount(), mesh.vertexCount());
  ASSERT_EQ(cs.offsets.size(), cs.size() + 1);
  // Kuhn grid: interior vertices have 14 neighbours; an x-min/y-min/z-min
  // corner (0, 0, 0) lies on the cell diagonal of all 6 tets of its cell.
  EXPECT_EQ(ring.rowSize(0), 7u);
  std::size_t interior = 1 + 5 * (1 + 3 * 1);  // vertex (1, 1, 1) of a 5 x 3 x 4 lattice
  EXPECT_EQ(ring.rowSize(interior), 14u);

  for (uint32_t c = 0; c < cs.size(); ++c) {
    const uint32_t v = cs.centerVertex[c];
    EXPECT_EQ(v, c);
    std::vector<uint32_t> expected(ring.begin(v), ring.end(v));
    expected.push_back(v);
    std::sort(expected.begin(), expected.end());
    std::vector<uint32_t> fromReference(reference[v].begin(), reference[v].end());
    fromReference.push_back(v);
    std::sort(fromReference.begin(), fromReference.end());
    std::vector<uint32_t> members(cs.memberVertex.begin() + cs.offsets[c], cs.memberVertex.begin() + cs.offsets[c + 1]);
    EXPECT_EQ(members, expected) << "cluster " << c;
    EXPECT_EQ(members, fromReference) << "cluster " << c;

    // Weights: mass, or mass / (number of clusters the member belongs to,
    // which on a closed mesh is 1 + its 1-ring size).
    double wsum = 0.0;
    Eigen::Vector3d wq = Eigen::Vector3d::Zero(), wx = Eigen::Vector3d::Zero();
    Eigen::Matrix3d aqq = Eigen::Matrix3d::Zero();
    double qScale = 0.0;
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
      const uint32_t m = cs.memberVertex[s];
      EXPECT_EQ(cs.memberCluster[s], c);
      double expectedWeight = mesh.mass[m];
      if (mode == WeightMode::MassOverClusterCount) expectedWeight /= double(1 + ring.rowSize(m));
      EXPECT_NEAR(cs.memberWeight[s], expectedWeight, 1e-6 * expectedWeight);
      const double w = cs.memberWeight[s];
      const Eigen::Vector3d q = toEigen(cs.memberRestOffset[s]);
      wsum += w;
      wq += w * q;
      wx += w * toEigen(mesh.restPos[m]);
      aqq += w * q * q.transpose();
      qScale = std::max(qScale, q.norm());
      // q = x0 - c0.
      EXPECT_LT((q - (toEigen(mesh.restPos[m]) - toEigen(cs.restCentroid[c]))).norm(), 1e-6);
    }
    EXPECT_NEAR(cs.invTotalWeight[c] * wsum, 1.0, 1e-6) << "cluster " << c;
    EXPECT_LT(wq.norm(), 1e-6 * wsum * qScale) << "cluster " << c;  // rest offsets centred
    EXPECT_LT((wx / wsum - toEigen(cs.restCentroid[c])).norm(), 1e-6) << "cluster " << c;

    Eigen::Matrix3d inv;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) inv(i, j) = cs.invAqq[c][std::size_t(3 * j + i)];
    EXPECT_LT((inv * aqq - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-5) << "cluster " << c;

    EXPECT_TRUE(cs.valid[c]);
    EXPECT_EQ(cs.rotationWarm[c], 0);
    EXPECT_EQ(cs.cooldown[c], 0);
  }
}

// Jacobi averages a vertex over its clusters; with m / n weights the
// weights of a vertex over all its clusters add up to its mass, which is
// what keeps the total momentum.
TEST_P(SimClusters, VertexSlotsAndWeightTotals) {
  const WeightMode mode = GetParam();
  TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 1.0, 1.0}, 3, 2, 2);
  Csr vertexTets = buildVertexTets(mesh);
  Csr ring = buildOneRing(mesh, vertexTets);
  ClusterSet cs = buildClusters(mesh, ring, mode);
  ASSERT_EQ(cs.vertexSlots.rows(), mesh.vertexCount());
  ASSERT_EQ(cs.vertexSlots.items.size(), cs.memberCount());
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    EXPECT_EQ(cs.vertexSlots.rowSize(v), 1 + ring.rowSize(v)) << "vertex " << v;
    double total = 0.0;
    uint32_t previous = 0;
    for (const uint32_t* s = cs.vertexSlots.begin(v); s != cs.vertexSlots.end(v); ++s) {
      EXPECT_EQ(cs.memberVertex[*s], v);
      if (s != cs.vertexSlots.begin(v)) {
        EXPECT_GT(*s, previous);  // ascending: fixed gather order
      }
      previous = *s;
      total += cs.memberWeight[*s];
    }
    const double expected = mode == WeightMode::Mass ? mesh.mass[v] * double(1 + ring.rowSize(v)) : mesh.mass[v];
    EXPECT_NEAR(total, expected, 1e-6 * expected) << "vertex " << v;
  }
}

INSTANTIATE_TEST_SUITE_P(SimWeightModes, SimClusters,
                         ::testing::Values(WeightMode::Mass, WeightMode::MassOverClusterCount),
                         [](const ::testing::TestParamInfo<WeightMode>& info) {
                           return info.param == WeightMode::Mass ? "Mass" : "MassOverClusterCount";
                         });

// A cluster needs 4 members and a non-flat rest shape; a single tet gives
// four clusters of 4 members each, the minimum.
TEST(SimClustersSmall, SingleTetGivesFourClusters) {
  TetMesh mesh = buildTetMesh(makeSingleTet(1.0), 1000.0);
  ClusterSet cs = test::clustersOf(mesh, WeightMode::Mass);
  ASSERT_EQ(cs.size(), 4u);
  for (uint32_t c = 0; c < 4; ++c) {
    EXPECT_EQ(cs.offsets[c + 1] - cs.offsets[c], 4u);
    // Every cluster is the whole tet, so its rest centroid is the tet's.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const Vec3f& p : mesh.restPos) centroid += toEigen(p) / 4.0;
    EXPECT_LT((toEigen(cs.restCentroid[c]) - centroid).norm(), 1e-6);
  }
}

}  // namespace
}  // namespace csmfrac
