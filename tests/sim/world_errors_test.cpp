// A World refuses settings it cannot simulate, with an error naming why.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/world.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

std::string worldError(TetMesh mesh, const WorldSettings& settings) {
  try {
    World world(std::move(mesh), settings);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(WorldErrors, DensityOutsideFloatRangeIsRefused) {
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 5, 0.9);
  settings.material.density = 1e-300;
  std::string message = worldError(test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1), settings);
  EXPECT_NE(message.find("gives vertex masses outside single-precision range"), std::string::npos) << message;
  settings.material.density = 1e300;
  message = worldError(test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1), settings);
  EXPECT_NE(message.find("gives vertex masses outside single-precision range"), std::string::npos) << message;
}

TEST(WorldErrors, AContactSettleOutOfRangeNamesTheKey) {
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 5, 0.9);
  for (double settle : {2.0, -0.1, std::numeric_limits<double>::quiet_NaN()}) {
    settings.contact.settle = settle;
    const std::string message = worldError(test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1), settings);
    EXPECT_EQ(message.rfind("contact.settle: ", 0), 0u) << message;
    EXPECT_NE(message.find(" must be in [0, 0.1]"), std::string::npos) << message;
  }
}

TEST(WorldErrors, HandleSelectingNothingNamesTheHandle) {
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 5, 0.9);
  settings.handles.push_back(test::fixedHandle("grip", test::sphereSelection({10, 10, 10}, 0.1)));
  EXPECT_EQ(worldError(test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1), settings),
            "handle \"grip\" selects no vertex of the mesh");
}

TEST(WorldErrors, DivergenceIsReportedNotPropagated) {
  WorldSettings settings = test::freeSettings(SweepType::Jacobi, 2, 0.9);
  settings.solver.gravity = {0, -1e37, 0};
  settings.solver.dtSeconds = 1.0;
  World world(test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1), settings);
  std::string message;
  try {
    for (int i = 0; i < 10; ++i) world.step();
  } catch (const Error& e) {
    message = e.what();
    EXPECT_EQ(e.kind(), ErrorKind::Simulation);
  }
  EXPECT_NE(message.find("simulation diverged at step"), std::string::npos) << message;
}

}  // namespace
}  // namespace csmfrac
