// Internal damping (src/sim/deformation_damping.hpp): it removes a share of
// every cluster's non-rigid velocity, keeps rigid motion and the total
// linear and angular momentum, never adds kinetic energy, and does not
// depend on the thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "sim/deformation_damping.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

struct Problem {
  TetMesh mesh;
  ClusterSet clusters;
  std::vector<uint8_t> pinned;
};

// A 2 x 1 x 1 grid box, turned and sheared so that nothing is axis-aligned,
// with random velocities.
Problem makeProblem(unsigned seed, int cells = 3) {
  Problem pr{test::gridBox({0, 0, 0}, {2.0, 1.0, 1.0}, 2 * cells, cells, cells), {}, {}};
  pr.clusters = test::clustersOf(pr.mesh, WeightMode::Mass);
  pr.pinned.assign(pr.mesh.vertexCount(), 0);
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  for (std::size_t v = 0; v < pr.mesh.vertexCount(); ++v) {
    const Vec3f x = pr.mesh.restPos[v];
    pr.mesh.pos[v] = Vec3f{x.x + 0.2f * x.y, 0.8f * x.y - 0.3f * x.z, 0.3f * x.y + 1.1f * x.z};
    pr.mesh.vel[v] = Vec3f{noise(rng), noise(rng), noise(rng)};
  }
  return pr;
}

double kineticEnergy(const TetMesh& mesh) {
  double e = 0.0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) e += 0.5 * mesh.mass[v] * double(dot(mesh.vel[v], mesh.vel[v]));
  return e;
}

TEST(DeformationDamping, ShareIsOneMinusExpOfRateTimesDt) {
  EXPECT_EQ(dampingShare(0.0, 1.0 / 60.0), 0.0f);
  EXPECT_EQ(dampingShare(10.0, 0.0), 0.0f);
  EXPECT_NEAR(dampingShare(10.0, 1.0 / 60.0), 1.0 - std::exp(-10.0 / 60.0), 1e-7);
  EXPECT_LT(dampingShare(1e6, 1.0), 1.0f + 1e-7f);
}

TEST(DeformationDamping, KeepsMomentumAndRemovesEnergy) {
  Problem pr = makeProblem(5);
  const test::Momentum before = test::momentum(pr.mesh, pr.mesh.pos, pr.mesh.vel);
  const double energyBefore = kineticEnergy(pr.mesh);
  DampingScratch scratch;
  dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, 0.5f, 1, pr.mesh.vel, scratch);
  const test::Momentum after = test::momentum(pr.mesh, pr.mesh.pos, pr.mesh.vel);
  double mass = 0.0;
  for (float m : pr.mesh.mass) mass += m;
  // Float rounding of each velocity only.
  test::measured("linear momentum change / total mass", (after.linear - before.linear).norm() / mass);
  test::measured("angular momentum change / total mass", (after.angular - before.angular).norm() / mass);
  EXPECT_LT((after.linear - before.linear).norm(), 1e-7 * mass);
  EXPECT_LT((after.angular - before.angular).norm(), 1e-7 * mass);
  const double energyAfter = kineticEnergy(pr.mesh);
  EXPECT_LT(energyAfter, 0.8 * energyBefore);  // random motion is almost all non-rigid
  EXPECT_GT(energyAfter, 0.0);
}

TEST(DeformationDamping, LeavesRigidMotionAlone) {
  Problem pr = makeProblem(6);
  test::setRigidVelocity(pr.mesh, {0.3, -1.0, 2.0}, {1.5, 0.4, -0.7}, {1.0, 0.5, 0.5});
  const std::vector<Vec3f> rigid = pr.mesh.vel;
  DampingScratch scratch;
  dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, 0.9f, 1, pr.mesh.vel, scratch);
  float worst = 0.0f;
  for (std::size_t v = 0; v < rigid.size(); ++v) worst = std::max(worst, norm(pr.mesh.vel[v] - rigid[v]));
  EXPECT_LT(worst, 1e-5f);  // speeds up to about 4 m/s
}

// A rigid spin through many passes at the strongest share: angular
// momentum stays (the inertia solve is exact, not regularised).
TEST(DeformationDamping, RigidSpinKeepsItsMomentumOverManyPasses) {
  Problem pr = makeProblem(11);
  test::setRigidVelocity(pr.mesh, {0, 0, 0}, {0.5, 2.0, -1.0}, {1.0, 0.5, 0.5});
  const test::Momentum before = test::momentum(pr.mesh, pr.mesh.pos, pr.mesh.vel);
  DampingScratch scratch;
  for (int i = 0; i < 1000; ++i)
    dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, 1.0f, 1, pr.mesh.vel, scratch);
  const test::Momentum after = test::momentum(pr.mesh, pr.mesh.pos, pr.mesh.vel);
  const double change = (after.angular - before.angular).norm() / before.angular.norm();
  test::measured("angular momentum change after 1000 passes", change);
  EXPECT_LT(change, 1e-6);
}

// A turning handle carries the material rigidly: its vertices sit at
// their end-of-step targets, and the fit takes them at the step's start.
TEST(DeformationDamping, TurningHandleIsNotDeformation) {
  Problem pr = makeProblem(12);
  const float dt = 1.0f / 60.0f;
  test::setRigidVelocity(pr.mesh, {0, 0, 0}, {0.0, 0.0, 3.0}, {1.0, 0.5, 0.5});
  for (std::size_t v = 0; v < pr.pinned.size(); ++v) {
    pr.pinned[v] = pr.mesh.restPos[v].x < 0.01f ? 1 : 0;
    if (pr.pinned[v]) pr.mesh.pos[v] += pr.mesh.vel[v] * dt;  // moved to its target
  }
  const std::vector<Vec3f> before = pr.mesh.vel;
  DampingScratch scratch;
  dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, dt, 1.0f, 1, pr.mesh.vel, scratch);
  float worst = 0.0f;
  for (std::size_t v = 0; v < before.size(); ++v) worst = std::max(worst, norm(pr.mesh.vel[v] - before[v]));
  EXPECT_LT(worst, 1e-5f);  // speeds up to about 4 m/s
}

TEST(DeformationDamping, EnergyNeverGrowsAtAnyShare) {
  for (float share : {0.1f, 0.5f, 1.0f}) {
    Problem pr = makeProblem(7);
    const double before = kineticEnergy(pr.mesh);
    DampingScratch scratch;
    for (int i = 0; i < 20; ++i) {
      const double e = kineticEnergy(pr.mesh);
      dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, share, 1, pr.mesh.vel, scratch);
      EXPECT_LE(kineticEnergy(pr.mesh), e * (1.0 + 1e-6)) << "share " << share << ", pass " << i;
    }
    EXPECT_LT(kineticEnergy(pr.mesh), before);
  }
}

TEST(DeformationDamping, PinnedVerticesKeepTheirVelocity) {
  Problem pr = makeProblem(8);
  for (std::size_t v = 0; v < pr.pinned.size(); ++v) pr.pinned[v] = pr.mesh.restPos[v].x < 0.01f ? 1 : 0;
  const std::vector<Vec3f> before = pr.mesh.vel;
  DampingScratch scratch;
  dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, 0.5f, 1, pr.mesh.vel, scratch);
  int pinned = 0, changed = 0;
  for (std::size_t v = 0; v < before.size(); ++v) {
    if (pr.pinned[v]) {
      ++pinned;
      EXPECT_EQ(std::memcmp(&before[v], &pr.mesh.vel[v], sizeof(Vec3f)), 0) << "vertex " << v;
    } else {
      changed += std::memcmp(&before[v], &pr.mesh.vel[v], sizeof(Vec3f)) != 0;
    }
  }
  EXPECT_EQ(pinned, 16);  // the x = 0 face of a 6 x 3 x 3 grid
  EXPECT_EQ(changed, int(before.size()) - pinned);
}

// 2541 clusters: two threads' worth (one per 1024 clusters).
TEST(DeformationDamping, SameBitsOnOneAndTwoThreads) {
  Problem one = makeProblem(9, 10), two = makeProblem(9, 10);
  ASSERT_GE(one.clusters.validCount(), 2048u);
  DampingScratch a, b;
  dampDeformation(one.clusters, one.mesh.pos, one.mesh.mass, one.pinned, 0.0f, 0.3f, 1, one.mesh.vel, a);
  dampDeformation(two.clusters, two.mesh.pos, two.mesh.mass, two.pinned, 0.0f, 0.3f, 2, two.mesh.vel, b);
  ASSERT_EQ(one.mesh.vel.size(), two.mesh.vel.size());
  EXPECT_EQ(std::memcmp(one.mesh.vel.data(), two.mesh.vel.data(), one.mesh.vel.size() * sizeof(Vec3f)), 0);
}

TEST(DeformationDamping, ZeroShareChangesNothing) {
  Problem pr = makeProblem(10);
  const std::vector<Vec3f> before = pr.mesh.vel;
  DampingScratch scratch;
  dampDeformation(pr.clusters, pr.mesh.pos, pr.mesh.mass, pr.pinned, 0.0f, 0.0f, 1, pr.mesh.vel, scratch);
  EXPECT_EQ(std::memcmp(before.data(), pr.mesh.vel.data(), before.size() * sizeof(Vec3f)), 0);
}

}  // namespace
}  // namespace csmfrac
