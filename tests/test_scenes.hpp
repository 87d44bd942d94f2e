// Scenes shared by the tests, in the spirit of Box2D's shared/ sample
// builders: the settings of the few scenes the tests simulate, written
// once, so that a test names the scene it runs and states only what it
// changes. Meshes stay in test_meshes.hpp (gridBox, cube494Path); a
// builder here gives the settings for a mesh the caller makes.
//
// Bars lie along +x from x = 0 (test::gridBox({0, 0, 0}, {length, ...})),
// so "held at one end" is the x = 0 face and "pulled at the other" is the
// x = length face. The boxes that select those faces reach 0.01 past them
// and far beyond the other two axes, so any cell count picks the whole
// face and nothing else.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "csmfrac/settings.hpp"

namespace csmfrac::test {

// --- Selections (rest frame) -------------------------------------------

// The vertices inside [lo, hi] (bounds inclusive).
inline Selection boxSelection(const Vec3d& lo, const Vec3d& hi) {
  Selection s;
  s.kind = Selection::Kind::Box;
  s.boxMin = lo;
  s.boxMax = hi;
  return s;
}

// The vertices within `radius` of `center` (inclusive).
inline Selection sphereSelection(const Vec3d& center, double radius) {
  Selection s;
  s.kind = Selection::Kind::Sphere;
  s.center = center;
  s.radius = radius;
  return s;
}

// The listed vertex ids.
inline Selection idSelection(std::vector<uint32_t> ids) {
  Selection s;
  s.kind = Selection::Kind::Ids;
  s.ids = std::move(ids);
  return s;
}

// --- Handles -----------------------------------------------------------

// Holds `select` at its rest position.
inline HandleSpec fixedHandle(std::string name, Selection select) {
  HandleSpec h;
  h.name = std::move(name);
  h.type = HandleSpec::Type::Fixed;
  h.select = std::move(select);
  return h;
}

// Holds the vertices in [lo, hi] at their rest positions.
inline HandleSpec fixedBox(std::string name, const Vec3d& lo, const Vec3d& hi) {
  return fixedHandle(std::move(name), boxSelection(lo, hi));
}

// Moves the vertices in [lo, hi] along an offset path (linear between
// keyframes, held at the ends).
inline HandleSpec scriptedBox(std::string name, const Vec3d& lo, const Vec3d& hi, std::vector<Keyframe> keyframes) {
  HandleSpec h = fixedBox(std::move(name), lo, hi);
  h.type = HandleSpec::Type::Scripted;
  h.keyframes = std::move(keyframes);
  return h;
}

// Pushes the vertices in [lo, hi] with a total force (newtons, spread by
// mass) during [0, endSeconds).
inline HandleSpec forceBox(std::string name, const Vec3d& lo, const Vec3d& hi, const Vec3d& force, double endSeconds) {
  HandleSpec h = fixedBox(std::move(name), lo, hi);
  h.type = HandleSpec::Type::Force;
  h.force = force;
  h.endSeconds = endSeconds;
  return h;
}

// The x = 0 face of a bar, held (the "wall").
inline HandleSpec barWall() { return fixedBox("wall", {-0.01, -1, -1}, {0.01, 2, 2}); }

// The x = length face of a bar, moved by `offset` over `seconds` from rest.
inline HandleSpec barPull(double length, const Vec3d& offset, double seconds) {
  return scriptedBox("pull", {length - 0.01, -1, -1}, {length + 0.01, 2, 2},
                     {{0.0, {0, 0, 0}}, {seconds, offset}});
}

// --- Scenes ------------------------------------------------------------

// A free object: no gravity, no handles, no fracture (momentum, rigid
// motion and return-to-rest tests).
inline WorldSettings freeSettings(SweepType sweep, int iterations, double alpha) {
  WorldSettings s;
  s.material.alpha = alpha;
  s.material.iterations = iterations;
  s.solver.sweep = sweep;
  s.solver.gravity = {0.0, 0.0, 0.0};
  s.fracture.enabled = false;
  return s;
}

// A cantilever: a bar held at its x = 0 face sagging under gravity, no
// fracture (stiffness and allocation tests).
inline WorldSettings heldBarSettings(SweepType sweep, int iterations, int threads = 1) {
  WorldSettings s;
  s.material.iterations = iterations;
  s.solver.sweep = sweep;
  s.solver.threads = threads;
  s.fracture.enabled = false;
  s.handles = {barWall()};
  return s;
}

// A bar of `length` held at x = 0 and pulled at x = length by `offset`
// over `seconds`, under gravity, no fracture: every free vertex moves
// every step (handle and determinism tests).
inline WorldSettings pulledBarSettings(double length, const Vec3d& offset, double seconds, int iterations,
                                       SweepType sweep = SweepType::GaussSeidel, int threads = 1) {
  WorldSettings s = heldBarSettings(sweep, iterations, threads);
  s.handles.push_back(barPull(length, offset, seconds));
  return s;
}

// The pulled bar with fracture on (thesis mode, default threshold 1.5 and
// cooldown): few sweeps leave the stretch near the pulled face, so it
// tears there again and again (the fracturing determinism tests).
inline WorldSettings tornBarSettings(double length, const Vec3d& offset, double seconds, int iterations,
                                     SweepType sweep = SweepType::GaussSeidel, int threads = 1) {
  WorldSettings s = pulledBarSettings(length, offset, seconds, iterations, sweep, threads);
  s.fracture.enabled = true;
  return s;
}

// Thesis §7.1.2 on data/cube494 (cube494Path()), as scenes/cube_pull.json
// has it: top face held, the lower part pulled down 0.8 over 2 s by two
// handles, then the right one 0.8 to +x; 100 Gauss-Seidel sweeps, gamma
// 1.5. A test checks that it stays equal to the shipped scene.
inline WorldSettings cube494PullSettings() {
  WorldSettings s;
  s.material.density = 1000.0;
  s.material.alpha = 0.9;
  s.material.iterations = 100;
  s.solver.sweep = SweepType::GaussSeidel;
  s.solver.dtSeconds = 1.0 / 60.0;
  s.fracture.enabled = true;
  s.fracture.mode = FractureMode::Thesis;
  s.fracture.threshold = 1.5;
  s.fracture.cooldownSteps = 10;
  s.handles = {
      fixedBox("top", {-1, 0.95, -1}, {2, 2, 2}),
      scriptedBox("bottom_left", {-1, -1, -1}, {0.45, 0.4, 2}, {{0.0, {0, 0, 0}}, {2.0, {0, -0.8, 0}}}),
      scriptedBox("bottom_right", {0.55, -1, -1}, {2, 0.4, 2},
                  {{0.0, {0, 0, 0}}, {2.0, {0, -0.8, 0}}, {4.0, {0.8, -0.8, 0}}}),
  };
  return s;
}

// A scene file shipped in scenes/ ("cube_pull", "single_tet", ...).
inline std::string shippedScenePath(const std::string& name) {
  return std::string(CSMFRAC_SOURCE_DIR) + "/scenes/" + name + ".json";
}

}  // namespace csmfrac::test
