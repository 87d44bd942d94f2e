// See the header. Every pass is over every vertex, and runs only in the
// step after a cut.
#include "sim/release_relaxation.hpp"

namespace csmfrac {

namespace {

// Mass, centre and inertia about the centre of every free released piece,
// over its valid vertices where they are now.
void freePieceInertia(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, ReleaseScratch& s) {
  const std::size_t np = s.piece.size();
  s.mass.assign(np, 0.0);
  s.center.assign(np, Vec3d{});
  s.inertia.assign(np, Mat3d::zero());
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!s.freeReleased(p) || !mesh.vertexValid[v]) continue;
    s.mass[p] += mesh.mass[v];
    s.center[p] += mesh.pos[v].cast<double>() * double(mesh.mass[v]);
  }
  for (std::size_t p = 0; p < np; ++p)
    if (s.mass[p] > 0.0) s.center[p] = s.center[p] / s.mass[p];
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!s.freeReleased(p) || !mesh.vertexValid[v]) continue;
    const double m = mesh.mass[v];
    const Vec3d r = mesh.pos[v].cast<double>() - s.center[p];
    s.inertia[p] += Mat3d::diagonal(dot(r, r) * m, dot(r, r) * m, dot(r, r) * m);
    s.inertia[p].addOuter(r * (-m), r);
  }
}

// The rigid acceleration the force handles give each released free piece
// they pull on: A = sum m a / M, and dW = I^-1 sum m r x a about its centre.
void rigidLoad(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, const std::vector<Vec3f>& accel,
               ReleaseScratch& s) {
  const std::size_t np = s.piece.size();
  freePieceInertia(mesh, vertexPiece, s);
  s.loadLinear.assign(np, Vec3d{});
  s.loadAngular.assign(np, Vec3d{});
  std::vector<Vec3d>& torque = s.spin;  // free until restoreAngularMomentum
  torque.assign(np, Vec3d{});
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!s.freeReleased(p) || !mesh.vertexValid[v]) continue;
    const double m = mesh.mass[v];
    const Vec3d a = accel[v].cast<double>();
    s.loadLinear[p] += a * m;
    torque[p] += cross(mesh.pos[v].cast<double>() - s.center[p], a) * m;
    if (accel[v].x != 0.0f || accel[v].y != 0.0f || accel[v].z != 0.0f) s.piece[p].loaded = true;
  }
  for (std::size_t p = 0; p < np; ++p) {
    Mat3d inv;
    if (!s.piece[p].loaded || !(s.mass[p] > 0.0)) continue;
    s.loadLinear[p] = s.loadLinear[p] / s.mass[p];
    if (invert(s.inertia[p], inv)) s.loadAngular[p] = inv * torque[p];
  }
}

}  // namespace

void splitReleasedPull(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                       const std::vector<uint8_t>& pinned, const std::vector<uint32_t>& seeds,
                       const std::vector<Vec3f>& goals, const Vec3f& gravity, const std::vector<Vec3f>& accel,
                       bool loadsInGoals, float alphaOverDt, float dt, float recoil, ReleaseScratch& scratch) {
  const std::size_t nv = mesh.vertexCount();
  scratch.piece.assign(pieceCount, ReleaseScratch::Piece{});
  scratch.shift.assign(nv, Vec3f{});
  for (uint32_t v : seeds)
    if (v < nv && mesh.vertexValid[v] && vertexPiece[v] != kInvalidIndex) scratch.piece[vertexPiece[v]].released = true;
  for (std::size_t v = 0; v < nv; ++v) {
    const uint32_t p = vertexPiece[v];
    if (p != kInvalidIndex && pinned[v]) scratch.piece[p].held = true;
  }
  rigidLoad(mesh, vertexPiece, accel, scratch);
  const float keep = (1.0f - recoil) * dt;
  for (std::size_t v = 0; v < nv; ++v) {
    const uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex || !scratch.piece[p].released || pinned[v] || !mesh.vertexValid[v]) continue;
    Vec3f pull = (goals[v] - mesh.pos[v]) * alphaOverDt;
    // A load in the goals is in the pull already.
    const Vec3f after = loadsInGoals ? Vec3f{} : accel[v];
    if (scratch.piece[p].held) {
      pull += (gravity + after) * dt;
    } else if (scratch.piece[p].loaded) {
      const Vec3d r = mesh.pos[v].cast<double>() - scratch.center[p];
      const Vec3d carried = after.cast<double>() - scratch.loadLinear[p] - cross(scratch.loadAngular[p], r);
      pull += (carried * double(dt)).cast<float>();
    }
    scratch.shift[v] = pull * keep;
  }
}

void restoreAngularMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, std::vector<Vec3f>& vel,
                            ReleaseScratch& scratch) {
  freePieceInertia(mesh, vertexPiece, scratch);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!scratch.freeReleased(p) || !mesh.vertexValid[v]) continue;
    scratch.piece[p].lost += cross(scratch.shift[v].cast<double>(), vel[v].cast<double>()) * double(mesh.mass[v]);
  }
  std::vector<Vec3d>& spin = scratch.spin;
  spin.assign(scratch.piece.size(), Vec3d{});
  for (std::size_t p = 0; p < scratch.piece.size(); ++p) {
    Mat3d inv;
    if (scratch.freeReleased(uint32_t(p)) && invert(scratch.inertia[p], inv))
      spin[p] = inv * (scratch.piece[p].lost * -1.0);
  }
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!scratch.freeReleased(p) || !mesh.vertexValid[v]) continue;
    vel[v] += cross(spin[p], mesh.pos[v].cast<double>() - scratch.center[p]).cast<float>();
  }
}

}  // namespace csmfrac
