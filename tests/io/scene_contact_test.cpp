// The scene keys of contact (docs/scenes.md): "transform", "initial" and
// "colliders", read with errors that name the key, and the placement the
// mesh gets from "transform".
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/scene.hpp"

namespace csmfrac {
namespace {

const std::string kSource = "c.json";

std::string sceneWith(const std::string& extra) {
  return R"({"mesh": {"generator": "grid_box", "origin": [0, 1, 0], "size": [1, 1, 1], "cells": [1, 1, 1]})" +
         (extra.empty() ? "" : ", " + extra) + "}";
}

std::string errorOf(const std::string& extra) {
  try {
    parseScene(sceneWith(extra), kSource, "");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Scene) << e.what();
    return e.what();
  }
  return "no error";
}

TEST(SceneContact, CollidersAreRead) {
  const Scene s = parseScene(sceneWith(R"("colliders": [
      {"type": "plane"},
      {"name": "wedge", "type": "box", "min": [-1, -1, -1], "max": [1, 0, 1], "rotate": {"axis": [0, 0, 2], "degrees": 45},
       "friction": 0.1, "restitution": 0.7, "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 1, "offset": [1, 0, 0]}]},
      {"type": "sphere", "center": [0, 5, 0], "radius": 0.5}])"),
                             kSource, "");
  ASSERT_EQ(s.world.colliders.size(), 3u);
  const ColliderSpec& floor = s.world.colliders[0];
  EXPECT_EQ(floor.name, "collider0");
  EXPECT_EQ(floor.shape, ColliderSpec::Shape::Plane);
  EXPECT_EQ(floor.normal.y, 1.0);
  EXPECT_EQ(floor.friction, 0.5);
  EXPECT_EQ(floor.restitution, 0.0);
  const ColliderSpec& wedge = s.world.colliders[1];
  EXPECT_EQ(wedge.shape, ColliderSpec::Shape::Box);
  EXPECT_EQ(wedge.rotate.axis.z, 1.0);  // normalized
  EXPECT_EQ(wedge.rotate.degrees, 45.0);
  EXPECT_EQ(wedge.keyframes.size(), 2u);
  EXPECT_EQ(wedge.restitution, 0.7);
  EXPECT_EQ(s.world.colliders[2].radius, 0.5);
}

TEST(SceneContact, BadCollidersNameTheirKey) {
  const std::string at = kSource + ": colliders.0.";
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "plane", "normal": [0, 0, 0]}])"),
            at + "normal: must not be zero (it is the plane's normal)");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}])"),
            at + "radius: -1 is out of range (0, 1e+06]");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "box", "min": [0, 2, 0], "max": [1, 1, 1]}])"),
            at + "min: [0,2,0] is not below max [1,1,1] in y (the box needs a size in every direction)");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "cone"}])"),
            at + "type: \"cone\" is not one of \"plane\", \"box\" or \"sphere\"");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "plane", "radius": 1}])"),
            at + "radius: is not a key of a \"plane\" collider");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "plane", "restitution": 1.5}])"),
            at + "restitution: 1.5 is out of range [0, 1]");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "plane", "keyframes": [{"t": 0, "offset": [0, 0, 0], "angle": 5}]}])"),
            kSource + ": unknown key \"colliders.0.keyframes.0.angle\" (allowed here: t, offset)");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "plane"}, {"name": "collider0", "type": "plane"}])"),
            kSource + ": colliders.1.name: \"collider0\" is already the name of colliders.0");
  EXPECT_EQ(errorOf(R"("initial": {"spin": [0, 0, 0]})"),
            kSource + ": unknown key \"initial.spin\" (allowed here: velocity, angular_velocity)");
  EXPECT_EQ(errorOf(R"("transform": {"translate": [1e7, 0, 0]})"),
            kSource + ": transform.translate.0: 10000000.0 is out of range [-1e+06, 1e+06]");
  EXPECT_EQ(errorOf(R"("colliders": [{"type": "box", "min": [-1e38, -1, -1], "max": [1, 0, 1]}])"),
            at + "min.0: -1e+38 is out of range [-1e+06, 1e+06]");
  EXPECT_EQ(errorOf(R"("transform": {"scale": 0})"), kSource + ": transform.scale: 0 is out of range [1e-06, 1e+06]");
  EXPECT_EQ(errorOf(R"("contact": {"settle": 0.5})"), kSource + ": contact.settle: 0.5 is out of range [0, 0.1]");
  EXPECT_EQ(errorOf(R"("transform": {"rotate": {"axis": [0, 0, 0], "degrees": 5}})"),
            kSource + ": transform.rotate.axis: must not be zero (it is the rotation axis)");
}

TEST(SceneContact, TheTransformScalesTurnsThenMovesTheMesh) {
  const Scene s = parseScene(sceneWith(R"("transform": {"translate": [10, 0, 0], "rotate": {"axis": [0, 0, 1], "degrees": 90}, "scale": 2},
      "initial": {"velocity": [1, 2, 3], "angular_velocity": [0, 0, 4]})"),
                             kSource, "");
  EXPECT_EQ(s.world.initial.velocity.z, 3.0);
  EXPECT_EQ(s.world.initial.angularVelocity.z, 4.0);
  const RawTetMesh raw = loadSceneMesh(s);
  Scene plain = s;
  plain.transform = Placement{};
  const RawTetMesh before = loadSceneMesh(plain);
  ASSERT_EQ(raw.points.size(), before.points.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < raw.points.size(); ++i) {
    const Vec3d& p = before.points[i];
    const Vec3d want{10.0 - 2.0 * p.y, 2.0 * p.x, 2.0 * p.z};  // doubled, then a quarter turn about z: (x, y) -> (-y, x)
    worst = std::max(worst, norm(raw.points[i] - want));
  }
  EXPECT_LT(worst, 1e-12);
  // A scale that puts the mesh past the world's 1e6 m is refused.
  const Scene far = parseScene(sceneWith(R"("transform": {"scale": 1e6, "translate": [5e5, 0, 0]})"), kSource, "");
  try {
    (void)loadSceneMesh(far);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the placed mesh reaches past 1e6 m from the origin"), std::string::npos) << e.what();
  }
}

TEST(SceneContact, ObjectsAreReadAndEachHandleSelectsItsOwnObject) {
  const std::string two = R"({"objects": [
      {"name": "a", "mesh": {"generator": "grid_box", "cells": [1, 1, 1]},
       "handles": [{"name": "held", "type": "fixed", "select": {"ids": [0]}}]},
      {"mesh": {"generator": "grid_box", "cells": [1, 1, 1]}, "transform": {"translate": [0, 0, 0]},
       "initial": {"velocity": [0, 0, -2]},
       "handles": [{"name": "box", "type": "fixed", "select": {"box": {"min": [-1, -1, -1], "max": [2, 2, 2]}}}]}]})";
  const Scene s = parseScene(two, kSource, "");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[1].name, "object1");
  EXPECT_EQ(s.world.handles.size(), 2u);
  std::vector<uint32_t> starts;
  const RawTetMesh raw = loadSceneMesh(s, nullptr, nullptr, &starts);
  ASSERT_EQ(starts, (std::vector<uint32_t>{0, 8, 16}));
  const WorldSettings w = sceneWorldSettings(s, {}, starts);
  // The second object sits exactly on the first: its box holds both
  // objects' vertices, but selects only its own; ids count its own.
  EXPECT_EQ(w.handles[0].select.firstVertex, 0u);
  EXPECT_EQ(w.handles[0].select.endVertex, 8u);
  EXPECT_EQ(w.handles[1].select.firstVertex, 8u);
  ASSERT_EQ(w.objectMotions.size(), 2u);
  EXPECT_EQ(w.objectMotions[1].motion.velocity.z, -2.0);
  EXPECT_EQ(raw.points.size(), 16u);

  EXPECT_EQ(errorOf(R"("objects": [{"mesh": {"generator": "single_tet"}}])"),
            kSource + ": mesh: goes in each object of \"objects\" (give either \"mesh\" or \"objects\")");
  auto objectsError = [](const std::string& objects) {
    try {
      parseScene(R"({"objects": )" + objects + "}", kSource, "");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(objectsError("[]"), kSource + ": objects: must list at least one object");
  EXPECT_EQ(objectsError(R"([{"name": "x"}])"), kSource + ": objects.0.mesh: missing required key (give \"file\" or \"generator\")");
  EXPECT_EQ(objectsError(R"([{"mesh": {"generator": "single_tet", "reorder": "morton"}}])"),
            kSource + ": objects.0.mesh: \"reorder\" is not available for objects (only a single mesh)");
  EXPECT_EQ(objectsError(R"([{"mesh": {"generator": "single_tet"}, "handles": [{"name": "h", "type": "fixed", "select": {"ids": [0]}}]},
                             {"mesh": {"generator": "single_tet"}, "handles": [{"name": "h", "type": "fixed", "select": {"ids": [0]}}]}])"),
            kSource + ": objects.1.handles: handle name \"h\" is used by another object (names are unique in a scene)");
}

}  // namespace
}  // namespace csmfrac
