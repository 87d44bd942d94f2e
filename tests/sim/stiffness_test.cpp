// The iteration count is the stiffness (thesis §4.2, Fig. 4.4): more sweeps
// per step let a deformation travel further through the clusters, so a
// cantilever sags less. And shape matching pulls any deformation back to
// the rest shape.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>
#include <string>
#include <vector>

#include "csmfrac/world.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

using test::toEigen;
using test::toVec3f;

struct Sag {
  double final = 0.0;    // tip sag at the end
  double average = 0.0;  // mean over the second half of the run
};

// A 4 x 1 x 1 beam of 4 x 1 x 1 cells along x; the x = 0 face is held.
Sag cantileverSag(SweepType sweep, int iterations, int steps) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {4.0, 1.0, 1.0}, 4, 1, 1);
  WorldSettings settings = test::heldBarSettings(sweep, iterations);
  settings.solver.chebyshevRho = 0.0;  // the plain sweeps (acceleration: ChebyshevJacobiIsAsStiffAsGaussSeidel)
  settings.material.alpha = 0.9;
  settings.solver.damping = 2.0;
  World world(std::move(mesh), settings);
  EXPECT_EQ(world.handleVertices()[0].size(), 4u);

  std::vector<uint32_t> tip;
  for (uint32_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (world.restPositions()[v].x > 3.99f) tip.push_back(v);
  EXPECT_EQ(tip.size(), 4u);
  auto sagNow = [&] {
    double s = 0.0;
    for (uint32_t v : tip) s += double(world.restPositions()[v].y) - double(world.positions()[v].y);
    return s / double(tip.size());
  };
  Sag out;
  for (int i = 0; i < steps; ++i) {
    world.step();
    if (2 * i >= steps) out.average += sagNow();
  }
  out.average /= double(steps - steps / 2);
  out.final = sagNow();
  return out;
}

// Two seconds (120 steps) under gravity, alpha 0.9, damping 2/s. Measured tip
// sag at the end, iterations 1 / 2 / 5 / 10 / 20:
//   Gauss-Seidel 0.201 / 0.101 / 0.048 / 0.024 / 0.0107 m
//   Jacobi       1.31  / 0.731 / 0.286 / 0.156 / 0.069 m
// (plain Jacobi is the softer sweep: an update reaches only the 1-ring per
// sweep; the Gauss-Seidel stretch is measured on the result since the
// ninth session, which does not move a position).
// Each step up cuts the sag by at least 40%; the test asks for 20%.
TEST(WorldStiffness, MoreIterationsLessSag) {
  const int iterationCounts[] = {1, 2, 5, 10, 20};
  std::vector<Sag> previousSweep;
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    std::vector<Sag> sags;
    for (int n : iterationCounts) {
      sags.push_back(cantileverSag(sweep, n, 120));
      test::measured(std::string(toString(sweep)) + " iterations " + std::to_string(n) + " final sag",
                     sags.back().final);
      test::measured(std::string(toString(sweep)) + " iterations " + std::to_string(n) + " mean sag",
                     sags.back().average);
    }
    for (std::size_t i = 0; i < sags.size(); ++i) {
      EXPECT_GT(sags[i].final, 0.0) << toString(sweep) << " iterations " << iterationCounts[i];
      if (i == 0) continue;
      EXPECT_LT(sags[i].final, 0.8 * sags[i - 1].final)
          << toString(sweep) << ": " << iterationCounts[i] << " iterations vs " << iterationCounts[i - 1];
      EXPECT_LT(sags[i].average, 0.8 * sags[i - 1].average)
          << toString(sweep) << ": " << iterationCounts[i] << " iterations vs " << iterationCounts[i - 1];
    }
    // Gauss-Seidel (run first) is stiffer than Jacobi at every iteration count.
    for (std::size_t i = 0; i < previousSweep.size(); ++i)
      EXPECT_LT(previousSweep[i].final, sags[i].final) << "iterations " << iterationCounts[i];
    previousSweep = sags;
  }
}

// Chebyshev acceleration gives the Jacobi sweep about the stiffness of
// Gauss-Seidel at the same iteration count. A 2 x 0.4 x 0.4 m cantilever
// (20 x 4 x 4 cells, the stress suite's bar), 100 iterations, damping 2/s,
// 2 s under gravity; mean tip sag over the second second:
// Gauss-Seidel 0.075 m, Jacobi 0.87 m plain and 0.053 m accelerated
// (rho 0.999, the default). The plain sweep's update shrinks by 0.9987 per
// iteration on this bar once the fast modes are gone (measured over
// iterations 1000-1200 of one step), so 0.999 is about its spectral radius.
double barSag(SweepType sweep, double rho) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {2.0, 0.4, 0.4}, 20, 4, 4);
  WorldSettings settings = test::heldBarSettings(sweep, 100);
  settings.solver.damping = 2.0;
  settings.solver.chebyshevRho = rho;
  World world(std::move(mesh), settings);
  std::vector<uint32_t> tip;
  for (uint32_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (world.restPositions()[v].x > 1.99f) tip.push_back(v);
  EXPECT_EQ(tip.size(), 25u);
  double sum = 0.0;
  for (int i = 0; i < 120; ++i) {
    world.step();
    if (i < 60) continue;
    for (uint32_t v : tip) sum += double(world.restPositions()[v].y) - double(world.positions()[v].y);
  }
  return sum / (60.0 * double(tip.size()));
}

TEST(WorldStiffness, ChebyshevJacobiIsAsStiffAsGaussSeidel) {
  const double gaussSeidel = barSag(SweepType::GaussSeidel, 0.999);  // rho is Jacobi's only
  const double plain = barSag(SweepType::Jacobi, 0.0);
  const double accelerated = barSag(SweepType::Jacobi, 0.999);
  test::measured("Gauss-Seidel mean sag", gaussSeidel);
  test::measured("Jacobi mean sag, plain", plain);
  test::measured("Jacobi mean sag, Chebyshev", accelerated);
  EXPECT_GT(plain, 5.0 * gaussSeidel);
  EXPECT_GT(accelerated, 0.0);
  EXPECT_LT(accelerated, 1.5 * gaussSeidel);
  EXPECT_GT(accelerated, 0.5 * gaussSeidel);
}

// A randomly perturbed free object (no gravity, no handles, damping 3/s)
// returns to its rest shape up to a rigid motion: from 36% edge strain to
// float round-off in 9 s (540 steps). Measured at the end: rigid-fit
// residual 2.9e-7 / 3.6e-7 of the box diagonal and edge strain 1.4e-6 /
// 1.8e-6 (Gauss-Seidel / Jacobi); after 180 steps they are still ~6e-4 and
// ~4e-3, so the decay is exponential and nothing is left stuck.
TEST(WorldStiffness, PerturbedObjectReturnsToRest) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 0.5, 0.5}, 4, 2, 2);
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> u(-0.05, 0.05);  // 20% of a 0.25 m cell
    for (Vec3f& p : mesh.pos) p += toVec3f({u(rng), u(rng), u(rng)});
    const double size = test::restDiagonal(mesh);
    const double startResidual = test::fitRigid(mesh, mesh.pos).maxResidual / size;
    const double startStrain = test::maxEdgeStrain(mesh, mesh.pos);
    WorldSettings settings = test::freeSettings(sweep, 10, 0.5);
    settings.solver.damping = 3.0;
    settings.material.damping = 0.0;  // the drag alone (internal damping: the next test)
    World world(std::move(mesh), settings);
    for (int i = 0; i < 270; ++i) world.step();
    const double halfwayResidual = test::fitRigid(world.mesh(), world.positions()).maxResidual / size;
    for (int i = 0; i < 270; ++i) world.step();
    const double residual = test::fitRigid(world.mesh(), world.positions()).maxResidual / size;
    const double strain = test::maxEdgeStrain(world.mesh(), world.positions());
    const std::string label = toString(sweep);
    test::measured(label + " start residual", startResidual);
    test::measured(label + " start strain", startStrain);
    test::measured(label + " end residual", residual);
    test::measured(label + " end strain", strain);
    EXPECT_GT(startResidual, 0.02) << label;
    test::measured(label + " halfway residual", halfwayResidual);
    EXPECT_LT(residual, 2e-6) << label;
    EXPECT_LT(strain, 1e-5) << label;
    EXPECT_LT(residual, 0.1 * halfwayResidual) << label;
  }
}

}  // namespace
}  // namespace csmfrac

namespace csmfrac {
namespace {

// Internal damping (material.damping, on by default) stops a perturbed
// free object vibrating, where the undamped scheme keeps its energy: the
// same 20% perturbation, 2 s (120 steps) at alpha 0.5 and 10 iterations,
// no drag. Measured rigid-fit residuals after 2 s, of the box diagonal:
// 10/s: 5.9e-4 / 1.9e-3; 0/s: 3.9e-2 / 4.7e-2 (Gauss-Seidel / Jacobi).
TEST(WorldStiffness, InternalDampingStopsVibrationOnly) {
  for (SweepType sweep : {SweepType::GaussSeidel, SweepType::Jacobi}) {
    double residual[2] = {};
    for (int damped = 0; damped < 2; ++damped) {
      TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 0.5, 0.5}, 4, 2, 2);
      std::mt19937 rng(8);
      std::uniform_real_distribution<double> u(-0.05, 0.05);
      for (Vec3f& p : mesh.pos) p += toVec3f({u(rng), u(rng), u(rng)});
      const double size = test::restDiagonal(mesh);
      WorldSettings settings = test::freeSettings(sweep, 10, 0.5);
      settings.material.damping = damped ? 10.0 : 0.0;
      World world(std::move(mesh), settings);
      for (int i = 0; i < 120; ++i) world.step();
      residual[damped] = test::fitRigid(world.mesh(), world.positions()).maxResidual / size;
    }
    const std::string label = toString(sweep);
    test::measured(label + " residual after 2 s, undamped", residual[0]);
    test::measured(label + " residual after 2 s, damped", residual[1]);
    EXPECT_GT(residual[0], 0.02) << label;  // still ringing
    EXPECT_LT(residual[1], 5e-3) << label;  // nearly at rest
    EXPECT_LT(residual[1], 0.1 * residual[0]) << label;
  }
}

// Rigid motion is not damped: a body falling and spinning under gravity
// with internal damping keeps v = g t and its spin, where the drag
// (solver.damping) slows both.
TEST(WorldStiffness, InternalDampingLeavesFallAndSpinAlone) {
  TetMesh mesh = test::gridBox({-0.5, -0.5, -0.5}, {1.0, 1.0, 1.0}, 3, 3, 3);
  const Eigen::Vector3d omega(0.0, 2.0, 0.0);
  test::setRigidVelocity(mesh, {0, 0, 0}, omega, test::restCentroid(mesh));
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 20, 0.9);
  settings.solver.gravity = {0.0, -9.81, 0.0};
  settings.material.damping = 50.0;  // strong, so any leak into rigid motion would show
  World world(std::move(mesh), settings);
  const test::Momentum before = test::momentum(world.mesh(), world.positions(), world.velocities());
  for (int i = 0; i < 60; ++i) world.step();
  double mass = 0.0;
  for (std::size_t v = 0; v < world.mesh().vertexCount(); ++v) mass += world.mesh().mass[v];
  const test::Momentum after = test::momentum(world.mesh(), world.positions(), world.velocities());
  const Eigen::Vector3d velocity = after.linear / mass;
  test::measured("fall speed after 1 s (g t = 9.81)", -velocity.y());
  EXPECT_NEAR(velocity.y(), -9.81, 1e-3);
  EXPECT_NEAR(velocity.x(), 0.0, 1e-4);
  // Angular momentum about the centre of mass: the spin's, unchanged.
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (std::size_t v = 0; v < world.mesh().vertexCount(); ++v)
    com += double(world.mesh().mass[v]) * test::toEigen(world.positions()[v]);
  com /= mass;
  const Eigen::Vector3d spin = after.angular - com.cross(after.linear);
  test::measured("spin angular momentum kept", spin.norm() / before.angular.norm());
  EXPECT_NEAR(spin.norm() / before.angular.norm(), 1.0, 1e-3);
}

}  // namespace
}  // namespace csmfrac
