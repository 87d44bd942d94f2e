// The step after a cut (src/sim/release_relaxation.hpp): a free piece
// relaxes without losing angular momentum, and a held piece at rest under
// gravity gets no kick from the release.
#include <gtest/gtest.h>

#include <vector>

#include "sim/release_relaxation.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

constexpr float kDt = 1.0f / 60.0f;
constexpr float kAlpha = 0.9f;

Vec3d angularMomentum(const TetMesh& mesh, const std::vector<Vec3f>& x, const std::vector<Vec3f>& v) {
  Vec3d l{};
  for (std::size_t i = 0; i < x.size(); ++i) l += cross(x[i].cast<double>(), v[i].cast<double>()) * double(mesh.mass[i]);
  return l;
}

// One release step as stageIntegrate takes it (no damping).
void releaseStep(TetMesh& mesh, const std::vector<uint8_t>& pinned, const std::vector<Vec3f>& goals,
                 const Vec3f& gravity, float recoil, bool restore, std::vector<Vec3f> accel = {}) {
  const std::vector<uint32_t> piece(mesh.vertexCount(), 0);
  const std::vector<uint32_t> seeds{0};
  if (accel.empty()) accel.assign(mesh.vertexCount(), Vec3f{});
  ReleaseScratch scratch;
  splitReleasedPull(mesh, piece, 1, pinned, seeds, goals, gravity, accel, false, kAlpha / kDt, kDt, recoil, scratch);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (pinned[v]) continue;
    mesh.vel[v] = mesh.vel[v] + (goals[v] - mesh.pos[v]) * (kAlpha / kDt) + (gravity + accel[v]) * kDt -
                  scratch.shift[v] * (1.0f / kDt);
    mesh.pos[v] = mesh.pos[v] + mesh.vel[v] * kDt + scratch.shift[v];
  }
  if (restore) restoreAngularMomentum(mesh, piece, mesh.vel, scratch);
}

// A free grid box stretched 5% about its centre and spinning at 2 rad/s;
// its goals are its rest shape, so the pull is radial (no net impulse or
// torque). Relaxing it in position would slow its spin by about the share
// it contracts; the restored spin keeps its angular momentum.
TEST(ReleaseRelaxation, AFreeSpinningPieceKeepsItsAngularMomentum) {
  for (bool restore : {true, false}) {
    TetMesh mesh = test::gridBox({-0.5, -0.5, -0.5}, {1.0, 1.0, 1.0}, 3, 3, 3);
    const std::vector<uint8_t> pinned(mesh.vertexCount(), 0);
    std::vector<Vec3f> goals(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
      goals[v] = mesh.restPos[v];
      mesh.pos[v] = mesh.restPos[v] * 1.05f;
      mesh.vel[v] = cross(Vec3f{0.0f, 2.0f, 0.0f}, mesh.pos[v]);
    }
    const Vec3d before = angularMomentum(mesh, mesh.pos, mesh.vel);
    releaseStep(mesh, pinned, goals, Vec3f{}, 0.0f, restore);
    const Vec3d after = angularMomentum(mesh, mesh.pos, mesh.vel);
    const double change = norm(after - before) / norm(before);
    if (restore) {
      EXPECT_LT(change, 1e-5);
    } else {
      EXPECT_GT(change, 0.02);  // the loss the restore removes
    }
  }
}

// A grid box held at its top layer, hanging at rest under gravity: its
// pull is exactly what holds it up, -g dt per free vertex. A cut elsewhere
// in the piece releases nothing of that: every free vertex stays at rest.
TEST(ReleaseRelaxation, AHeldPieceAtRestGetsNoKick) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1.0, 1.0, 1.0}, 2, 2, 2);
  const Vec3f gravity{0.0f, -9.81f, 0.0f};
  std::vector<uint8_t> pinned(mesh.vertexCount(), 0);
  std::vector<Vec3f> goals(mesh.vertexCount());
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    pinned[v] = mesh.restPos[v].y > 0.99f;
    mesh.vel[v] = Vec3f{};
    goals[v] = mesh.pos[v] - gravity * (kDt * kDt / kAlpha);  // the pull that cancels g dt
  }
  releaseStep(mesh, pinned, goals, gravity, 0.0f, true);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) EXPECT_LT(norm(mesh.vel[v]), 1e-5f) << "vertex " << v;
}

// A free grid box that a force handle pulls at its +x end, accelerating as
// a whole: its pull carries the load from the pulled end to the rest,
// (A + dW x r - accel) dt per vertex, A and dW the rigid motion the load
// gives it. None of that is released: after the step every vertex moves
// with that rigid motion.
TEST(ReleaseRelaxation, AFreePieceUnderAForceKeepsThePullThatCarriesIt) {
  TetMesh mesh = test::gridBox({-0.5, -0.5, -0.5}, {1.0, 1.0, 1.0}, 3, 3, 3);
  const std::size_t nv = mesh.vertexCount();
  const std::vector<uint8_t> pinned(nv, 0);
  std::vector<Vec3f> accel(nv, Vec3f{});
  double mass = 0.0;
  Vec3d center{}, force{};
  for (std::size_t v = 0; v < nv; ++v) {
    if (mesh.restPos[v].x > 0.4f) accel[v] = Vec3f{200.0f, 0.0f, 30.0f};
    mass += mesh.mass[v];
    center += mesh.pos[v].cast<double>() * double(mesh.mass[v]);
    force += accel[v].cast<double>() * double(mesh.mass[v]);
  }
  center = center / mass;
  Vec3d torque{};
  Mat3d inertia = Mat3d::zero();
  for (std::size_t v = 0; v < nv; ++v) {
    const double m = mesh.mass[v];
    const Vec3d r = mesh.pos[v].cast<double>() - center;
    torque += cross(r, accel[v].cast<double>()) * m;
    inertia += Mat3d::diagonal(dot(r, r) * m, dot(r, r) * m, dot(r, r) * m);
    inertia.addOuter(r * (-m), r);
  }
  Mat3d inv;
  ASSERT_TRUE(invert(inertia, inv));
  const Vec3d linear = force / mass, angular = inv * torque;
  std::vector<Vec3f> rigid(nv), goals(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    rigid[v] = (linear + cross(angular, mesh.pos[v].cast<double>() - center)).cast<float>();
    mesh.vel[v] = Vec3f{};
    goals[v] = mesh.pos[v] + (rigid[v] - accel[v]) * (kDt * kDt / kAlpha);
  }
  releaseStep(mesh, pinned, goals, Vec3f{}, 0.0f, true, accel);
  for (std::size_t v = 0; v < nv; ++v) EXPECT_LT(norm(mesh.vel[v] - rigid[v] * kDt), 1e-4f) << "vertex " << v;
}

}  // namespace
}  // namespace csmfrac
