// Shape matching moves working positions without external forces, so a step
// without gravity or handles must keep linear and angular momentum (DESIGN
// §5). Gauss-Seidel keeps sum(m p) per cluster when members weigh their
// mass; Jacobi averages a vertex over its n clusters, so members weigh m / n
// (clusters.hpp, WeightMode).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "csmfrac/world.hpp"
#include "sim/sweeps.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

using test::toEigen;
using test::toVec3f;

// Grid box off the origin (so sum m x cross v has a c cross P part) with
// every vertex moved by up to `amplitude` (relative to the cell size).
TetMesh perturbedBox(double amplitude, unsigned seed) {
  TetMesh mesh = test::gridBox({-0.3, -0.1, 0.2}, {1.0, 0.75, 0.5}, 4, 3, 2);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude * 0.25, amplitude * 0.25);
  for (Vec3f& p : mesh.pos) p += toVec3f({u(rng), u(rng), u(rng)});
  return mesh;
}

Eigen::Vector3d massWeightedSum(const TetMesh& mesh, const std::vector<Vec3f>& p) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (std::size_t v = 0; v < p.size(); ++v) s += double(mesh.mass[v]) * toEigen(p[v]);
  return s;
}

struct MomentumCase {
  const char* name;
  SweepType sweep;
  int iterations;          // sweeps per step
  int rotationIterations;  // warm Müller updates per cluster per later sweep
  double linearLimit, angularLimit;
};

// One step of a 1%-perturbed, spinning (|omega| = 2.3 rad/s) and translating
// (0.6 m/s) object. Each cluster fit conserves its members' momenta, but a
// Gauss-Seidel sweep leaves a second-order net torque (~3e-5 here) and both
// sweeps drift by float round-off amplified by alpha / dt (~1e-6 per
// sweep); the World projects both out of every free piece after the sweeps
// (src/sim/momentum_projection.cpp), so 1e-5 holds for every case.
TEST(WorldMomentum, OneStepConservesLinearAndAngularMomentum) {
  const MomentumCase cases[] = {
      {"gauss-seidel 1 sweep", SweepType::GaussSeidel, 1, 2, 1e-5, 1e-5},  // measured 2.4e-7, 2.9e-7
      {"jacobi 1 sweep", SweepType::Jacobi, 1, 2, 1e-5, 1e-5},
      {"gauss-seidel 10 sweeps, 20 updates", SweepType::GaussSeidel, 10, 20, 1e-5, 1e-5},
      {"jacobi 10 sweeps, 20 updates", SweepType::Jacobi, 10, 20, 1e-5, 1e-5},
      {"gauss-seidel 10 sweeps, 2 updates", SweepType::GaussSeidel, 10, 2, 1e-5, 1e-5},
      {"jacobi 10 sweeps, 2 updates", SweepType::Jacobi, 10, 2, 1e-5, 1e-5},
  };
  for (const MomentumCase& k : cases) {
    TetMesh mesh = perturbedBox(0.01, 17);
    test::setRigidVelocity(mesh, {0.5, -0.2, 0.3}, {1.0, -0.5, 2.0}, test::restCentroid(mesh));
    WorldSettings settings = test::freeSettings(k.sweep, k.iterations, 0.9);
    settings.solver.rotationIterations = k.rotationIterations;
    World world(std::move(mesh), settings);
    test::Momentum before = test::momentum(world.mesh(), world.positions(), world.velocities());
    const std::vector<Vec3f> startPos(world.positions().begin(), world.positions().end());
    world.step();
    test::Momentum after = test::momentum(world.mesh(), world.positions(), world.velocities());
    const double linearError = (after.linear - before.linear).norm() / before.linear.norm();
    const double angularError = (after.angular - before.angular).norm() / before.angular.norm();
    test::measured(std::string(k.name) + " linear momentum relative change", linearError);
    test::measured(std::string(k.name) + " angular momentum relative change", angularError);
    EXPECT_LT(linearError, k.linearLimit) << k.name;
    EXPECT_LT(angularError, k.angularLimit) << k.name;
    // The step did something: the perturbation was partly matched away.
    EXPECT_LT(test::fitRigid(world.mesh(), world.positions()).maxResidual,
              0.9 * test::fitRigid(world.mesh(), startPos).maxResidual)
        << k.name;
  }
}

// A free, undeformed cube spinning about its 3-fold axis keeps its angular
// momentum. With Müller's plain update capped at 2 warm updates (which
// cannot resolve the 0.025 rad turn per step) every step dragged the shape
// back toward last step's rotation: |L| fell to 1e-4 (Gauss-Seidel) or 0.24
// (Jacobi) of its value within one second. The Newton-scaled update
// resolves it in two.
TEST(WorldMomentum, FreeSpinKeepsAngularMomentum) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi, SweepType::ColoredGaussSeidel}) {
    TetMesh mesh = test::gridBox({-0.5, -0.5, -0.5}, {1.0, 1.0, 1.0}, 3, 3, 3);
    test::setRigidVelocity(mesh, {0, 0, 0}, Eigen::Vector3d(1, 1, 1).normalized() * 1.5, test::restCentroid(mesh));
    World world(std::move(mesh), test::freeSettings(sweep, 10, 1.0));
    test::Momentum before = test::momentum(world.mesh(), world.positions(), world.velocities());
    for (int i = 0; i < 60; ++i) world.step();
    test::Momentum after = test::momentum(world.mesh(), world.positions(), world.velocities());
    const double kept = after.angular.norm() / before.angular.norm();
    const double turned = std::acos(std::clamp(after.angular.normalized().dot(before.angular.normalized()), -1.0, 1.0));
    test::measured(std::string(toString(sweep)) + " |L| kept over 1 s", kept);
    test::measured(std::string(toString(sweep)) + " L direction change (rad)", turned);
    EXPECT_GT(kept, 0.999) << toString(sweep);  // measured 1.0000 / 1.0000
    EXPECT_LT(kept, 1.0 + 1e-3) << toString(sweep);
    EXPECT_LT(turned, 5e-4) << toString(sweep);  // measured 1.0e-4 / 4.3e-6
  }
}

// Many steps of a free, strongly deformed (5% of a cell), vibrating object
// at alpha 0.5. Without the momentum projection the one-step errors
// accumulated to linear 3.3e-4 / 8.1e-4, angular 3.4e-3 / 1.5e-3 over 60
// steps (GS / Jacobi); with Müller's plain 2-update step the angular change
// was ~1. Now both stay at float round-off, with internal damping on (its
// default) as without it.
TEST(WorldMomentum, ManyStepsKeepMomentum) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi, SweepType::ColoredGaussSeidel}) {
    TetMesh mesh = perturbedBox(0.05, 23);
    test::setRigidVelocity(mesh, {0.5, -0.2, 0.3}, {1.0, -0.5, 2.0}, test::restCentroid(mesh));
    World world(std::move(mesh), test::freeSettings(sweep, 10, 0.5));
    test::Momentum before = test::momentum(world.mesh(), world.positions(), world.velocities());
    for (int i = 0; i < 60; ++i) world.step();
    test::Momentum after = test::momentum(world.mesh(), world.positions(), world.velocities());
    const double linearError = (after.linear - before.linear).norm() / before.linear.norm();
    const double angularError = (after.angular - before.angular).norm() / before.angular.norm();
    const std::string label = toString(sweep);
    test::measured(label + " 60 steps linear change", linearError);
    test::measured(label + " 60 steps angular change", angularError);
    EXPECT_LT(linearError, 1e-5) << label;
    EXPECT_LT(angularError, 1e-5) << label;
  }
}

// The sweeps alone: sum(m p) is unchanged by either sweep with its own
// weight mode, and Jacobi with plain mass weights would break it (which is
// why the World picks MassOverClusterCount for Jacobi).
TEST(SimSweeps, PreserveMassWeightedSum) {
  TetMesh mesh = perturbedBox(0.2, 5);
  const double scale = test::restDiagonal(mesh) * totalMass(mesh);
  std::vector<uint8_t> pinned(mesh.vertexCount(), 0);
  SweepParams params;
  params.iterations = 5;
  const Eigen::Vector3d start = massWeightedSum(mesh, mesh.pos);

  struct Case {
    const char* name;
    SweepType sweep;
    WeightMode mode;
  };
  for (const Case& k : {Case{"gauss-seidel/mass", SweepType::GaussSeidel, WeightMode::Mass},
                        Case{"jacobi/mass-over-count", SweepType::Jacobi, WeightMode::MassOverClusterCount},
                        Case{"jacobi/mass", SweepType::Jacobi, WeightMode::Mass}}) {
    ClusterSet cs = test::clustersOf(mesh, k.mode);
    std::vector<Vec3f> p = mesh.pos;
    JacobiScratch scratch;
    if (k.sweep == SweepType::GaussSeidel)
      sweepGaussSeidel(cs, p, pinned, params);
    else
      sweepJacobi(cs, p, pinned, params, scratch);
    const double drift = (massWeightedSum(mesh, p) - start).norm() / scale;
    double moved = 0.0;
    for (std::size_t v = 0; v < p.size(); ++v) moved = std::max(moved, (toEigen(p[v]) - toEigen(mesh.pos[v])).norm());
    test::measured(std::string(k.name) + " drift of sum(m p)", drift);
    ASSERT_GT(moved, 1e-3) << k.name;  // the sweep really moved the vertices
    if (k.mode == WeightMode::Mass && k.sweep == SweepType::Jacobi)
      EXPECT_GT(drift, 1e-4) << k.name;  // measured 1.9e-3
    else
      EXPECT_LT(drift, 5e-7) << k.name;  // measured 5.0e-8 (GS), 8.3e-8 (Jacobi)
  }
}

}  // namespace
}  // namespace csmfrac
