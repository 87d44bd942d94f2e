// Masses come from rest volumes: each tet gives density * vol / 4 to each
// vertex, so the total mass is density times the total rest volume, whatever
// density the mesh was built with (DESIGN §2).
#include <gtest/gtest.h>

#include <cmath>

#include "csmfrac/world.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

void expectMassFromVolume(TetMesh mesh, double density, double expectedVolume, double volumeTolerance = 1e-9) {
  WorldSettings settings = test::freeSettings(SweepType::GaussSeidel, 1, 0.9);
  settings.material.density = density;
  World world(std::move(mesh), settings);
  const double volume = totalRestVolume(world.mesh());
  EXPECT_NEAR(volume, expectedVolume, volumeTolerance * expectedVolume);
  EXPECT_NEAR(totalMass(world.mesh()), density * volume, 1e-6 * density * volume);

  // Per vertex: the sum of a quarter of each incident tet's mass.
  std::vector<double> mass(world.mesh().vertexCount(), 0.0);
  for (std::size_t t = 0; t < world.mesh().tetCount(); ++t)
    for (uint32_t v : world.mesh().tets[t]) mass[v] += density * world.mesh().tetRestVolume[t] / 4.0;
  for (std::size_t v = 0; v < mass.size(); ++v)
    EXPECT_NEAR(world.mesh().mass[v], mass[v], 1e-6 * mass[v]) << "vertex " << v;
}

// Volume of the box a grid mesh represents once its corners are rounded to
// float (rest positions are float): the tets tile exactly that box.
double floatBoxVolume(const Vec3d& origin, const Vec3d& size) {
  double v = 1.0;
  for (int k = 0; k < 3; ++k) v *= double(float(origin[k] + size[k])) - double(float(origin[k]));
  return v;
}

TEST(WorldMass, TotalMassIsDensityTimesVolume) {
  // Built with density 1; the World recomputes with the material density.
  expectMassFromVolume(test::gridBox({0, 0, 0}, {1.0, 0.5, 0.75}, 4, 2, 3, 1.0), 1000.0, 0.375);
  // A 1 x 2 x 3 cm steel box 3.7 m from the origin: float rounding of its
  // corners changes the volume by 2.9e-6 relative, which floatBoxVolume has.
  const Vec3d origin{-2, 1, 3}, size{0.01, 0.02, 0.03};
  expectMassFromVolume(test::gridBox(origin, size, 3, 3, 3, 1.0), 7850.0, floatBoxVolume(origin, size));
  // Regular tet: its irrational coordinates are rounded to float (measured
  // 1.8e-8 relative volume change).
  expectMassFromVolume(buildTetMesh(makeSingleTet(2.0)), 2.5, std::pow(2.0, 3) / (6.0 * std::sqrt(2.0)), 1e-7);
}

TEST(WorldMass, Cube494MassIsDensityTimesVolume) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  // The unit cube (data/README.md); its boundary vertices lie exactly on the
  // faces, so the tets tile a volume of exactly 1.
  TetMesh mesh = buildTetMesh(readTetGen(test::cube494Path()), 1.0);
  ASSERT_EQ(mesh.tetCount(), 1944u);
  expectMassFromVolume(std::move(mesh), 1000.0, 1.0);
}

}  // namespace
}  // namespace csmfrac
