// Objects with their own materials (scene "objects[i].material" and
// "objects[i].fracture"; ObjectMaterial): their masses come from their own
// densities, through cuts too; an object whose fracture is off never
// breaks while the same object beside it does; a soft object stretches
// more than a stiff one under the same load; and bad values name their key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"

namespace csmfrac {
namespace {

// Two bars 1 x 0.2 x 0.2 m side by side along z, each held at its left end
// and pulled right at its other end by 0.4 m over 1 s (they break at
// gamma 1.5), with the objects' own keys `a` and `b` spliced in.
std::string twoBars(const std::string& a, const std::string& b) {
  auto bar = [](const char* name, double z, const std::string& extra) {
    const std::string zs = std::to_string(z), ze = std::to_string(z + 0.2);
    return std::string(R"({"name": ")") + name +
           R"(", "mesh": {"generator": "grid_box", "origin": [0, 0, )" + zs +
           R"(], "size": [1, 0.2, 0.2], "cells": [10, 2, 2]},
        "handles": [{"name": ")" + name + R"(.held", "type": "fixed", "select": {"box": {"min": [-1, -1, )" + zs +
           R"(], "max": [0.01, 1, )" + ze + R"(]}}},
                    {"name": ")" + name + R"(.pull", "type": "scripted", "select": {"box": {"min": [0.99, -1, )" + zs +
           R"(], "max": [2, 1, )" + ze + R"(]}},
                     "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 1, "offset": [0.4, 0, 0]}]}])" +
           extra + "}";
  };
  return R"({"frames": 60, "solver": {"gravity": [0, 0, 0]}, "contact": {"enabled": false}, "objects": [)" +
         bar("a", 0.0, a) + ", " + bar("b", 1.0, b) + "]}";
}

World worldOf(const std::string& text) { return makeSceneWorld(parseScene(text, "objects.json", "")); }

double massOf(const World& w, bool second) {
  double m = 0.0;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v] && (w.restPositions()[v].z > 0.6f) == second) m += w.mesh().mass[v];
  return m;
}

TEST(ObjectMaterials, EachObjectWeighsItsOwnDensityThroughItsCuts) {
  World w = worldOf(twoBars("", R"(, "material": {"density": 3000})"));
  EXPECT_NEAR(massOf(w, false), 1000.0 * 0.04, 1e-3);
  EXPECT_NEAR(massOf(w, true), 3000.0 * 0.04, 1e-3);
  for (int f = 0; f < 60; ++f) w.stepFrame();
  uint32_t brokeA = 0, brokeB = 0;
  for (const FractureEvent& e : w.fractureLog()) (e.restPoint.z > 0.6 ? brokeB : brokeA) += 1;
  EXPECT_GE(brokeA, 1u);  // both broke
  EXPECT_GE(brokeB, 1u);
  EXPECT_NEAR(massOf(w, false), 1000.0 * 0.04, 1e-3);
  EXPECT_NEAR(massOf(w, true), 3000.0 * 0.04, 1e-3);
}

TEST(ObjectMaterials, AnObjectWhoseFractureIsOffNeverBreaks) {
  World w = worldOf(twoBars("", R"(, "fracture": {"enabled": false})"));
  for (int f = 0; f < 60; ++f) w.stepFrame();
  uint32_t brokeA = 0, brokeB = 0;
  for (const FractureEvent& e : w.fractureLog()) (e.restPoint.z > 0.6 ? brokeB : brokeA) += 1;
  EXPECT_GE(brokeA, 1u);
  EXPECT_EQ(brokeB, 0u);
  // A threshold of its own: the same pull leaves a bar of gamma 3 whole.
  World tough = worldOf(twoBars(R"(, "fracture": {"threshold": 3})", ""));
  for (int f = 0; f < 60; ++f) tough.stepFrame();
  brokeA = brokeB = 0;
  for (const FractureEvent& e : tough.fractureLog()) (e.restPoint.z > 0.6 ? brokeB : brokeA) += 1;
  EXPECT_EQ(brokeA, 0u);
  EXPECT_GE(brokeB, 1u);
}

TEST(ObjectMaterials, ASoftObjectStretchesMoreThanAStiffOneUnderTheSameLoad) {
  // Each bar hangs from its top under gravity; 1e5 Pa against 1e7 Pa.
  auto bar = [](const char* name, double x, double youngs) {
    const std::string xs = std::to_string(x);
    return std::string(R"({"name": ")") + name + R"(", "mesh": {"generator": "grid_box", "origin": [)" + xs +
           R"(, 0, 0], "size": [0.2, 1, 0.2], "cells": [2, 10, 2]},
        "material": {"youngs_modulus": )" + std::to_string(youngs) + R"(},
        "handles": [{"name": ")" + name + R"(.top", "type": "fixed", "select": {"box": {"min": [)" + xs +
           R"(, 0.99, -1], "max": [)" + std::to_string(x + 0.2) + R"(, 2, 1]}}}]})";
  };
  World w = worldOf(R"({"material": {"youngs_modulus": 1e6}, "fracture": {"enabled": false}, "objects": [)" +
                    bar("soft", 0.0, 1e5) + ", " + bar("stiff", 1.0, 1e7) + "]}");
  for (int f = 0; f < 120; ++f) w.stepFrame();
  double lowSoft = 1e300, lowStiff = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v) {
    double& low = w.restPositions()[v].x < 0.5f ? lowSoft : lowStiff;
    low = std::min(low, double(w.positions()[v].y));
  }
  // rho g L^2 / (2 E): 4.9 cm for the soft bar, 0.05 mm for the stiff one.
  EXPECT_LT(lowSoft, -0.02);
  EXPECT_GT(lowStiff, -0.005);
}

TEST(ObjectMaterials, BadValuesNameTheirKey) {
  auto errorOf = [](const std::string& a) {
    try {
      (void)parseScene(twoBars(a, ""), "objects.json", "");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(errorOf(R"(, "material": {"density": 0})"),
            "objects.json: objects.0.material.density: 0 is out of range [1e-06, 1e+09]");
  EXPECT_EQ(errorOf(R"(, "material": {"youngs_modulus": 0.5})"),
            "objects.json: objects.0.material.youngs_modulus: 0.5 is out of range 0 or [1, 1e+12]");
  EXPECT_EQ(errorOf(R"(, "fracture": {"threshold": 1})"),
            "objects.json: objects.0.fracture.threshold: 1 is out of range (1, inf)");
  EXPECT_NE(errorOf(R"(, "material": {"alpha": 0.5})").find("objects.0.material"), std::string::npos);
  // The World checks what it is given directly, too.
  WorldSettings s;
  s.objectMotions = {{0, 4, {}, {}}};
  s.objectMotions[0].material.threshold = 0.5;
  RawTetMesh one;
  one.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  one.tets = {{0, 1, 2, 3}};
  one.tetLine = {0};
  try {
    World w(buildTetMesh(one, 1000.0), s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "objects.0.fracture.threshold: 0.5 is not above 1");
  }
}

}  // namespace
}  // namespace csmfrac
