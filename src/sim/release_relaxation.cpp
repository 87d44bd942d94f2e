// See the header. Both passes are over every vertex, and run only in the
// step after a cut.
#include "sim/release_relaxation.hpp"

namespace csmfrac {

namespace {

// Adds point mass m at r (from the centre) to an inertia tensor.
void addInertia(Mat3d& inertia, const Vec3d& r, double m) {
  inertia += Mat3d::diagonal(dot(r, r) * m, dot(r, r) * m, dot(r, r) * m);
  inertia.addOuter(r * (-m), r);
}

// The rigid acceleration the force handles give each released free piece
// they pull on: A = sum m a / M, and dW = I^-1 sum m r x a about its centre.
void rigidLoad(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, const std::vector<Vec3f>& accel,
               ReleaseScratch& s) {
  const std::size_t np = s.piece.size();
  s.loadCenter.assign(np, Vec3d{});
  s.loadLinear.assign(np, Vec3d{});
  s.loadAngular.assign(np, Vec3d{});
  s.loadForce.assign(np, Vec3d{});
  s.loadTorque.assign(np, Vec3d{});
  s.loadMass.assign(np, 0.0);
  s.loadInertia.assign(np, Mat3d::zero());
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex || !mesh.vertexValid[v] || !s.loadedCandidate(p)) continue;
    const double m = mesh.mass[v];
    s.loadMass[p] += m;
    s.loadCenter[p] += mesh.pos[v].cast<double>() * m;
    s.loadForce[p] += accel[v].cast<double>() * m;
    if (accel[v].x != 0.0f || accel[v].y != 0.0f || accel[v].z != 0.0f) s.piece[p].loaded = true;
  }
  for (std::size_t p = 0; p < np; ++p)
    if (s.piece[p].loaded && s.loadMass[p] > 0.0) {
      s.loadCenter[p] = s.loadCenter[p] / s.loadMass[p];
      s.loadLinear[p] = s.loadForce[p] / s.loadMass[p];
    }
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex || !mesh.vertexValid[v] || !s.piece[p].loaded) continue;
    const double m = mesh.mass[v];
    const Vec3d r = mesh.pos[v].cast<double>() - s.loadCenter[p];
    s.loadTorque[p] += cross(r, accel[v].cast<double>()) * m;
    addInertia(s.loadInertia[p], r, m);
  }
  for (std::size_t p = 0; p < np; ++p) {
    Mat3d inv;
    if (s.piece[p].loaded && invert(s.loadInertia[p], inv)) s.loadAngular[p] = inv * s.loadTorque[p];
  }
}

}  // namespace

void splitReleasedPull(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                       const std::vector<uint8_t>& pinned, const std::vector<uint32_t>& seeds,
                       const std::vector<Vec3f>& goals, const Vec3f& gravity, const std::vector<Vec3f>& accel,
                       float alphaOverDt, float dt, float recoil, ReleaseScratch& scratch) {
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
    if (scratch.piece[p].held) {
      pull += (gravity + accel[v]) * dt;
    } else if (scratch.piece[p].loaded) {
      const Vec3d r = mesh.pos[v].cast<double>() - scratch.loadCenter[p];
      const Vec3d carried = accel[v].cast<double>() - scratch.loadLinear[p] - cross(scratch.loadAngular[p], r);
      pull += (carried * double(dt)).cast<float>();
    }
    scratch.shift[v] = pull * keep;
  }
}

void restoreAngularMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, std::vector<Vec3f>& vel,
                            ReleaseScratch& scratch) {
  std::vector<ReleaseScratch::Piece>& piece = scratch.piece;
  auto restores = [&](uint32_t p) { return p != kInvalidIndex && piece[p].released && !piece[p].held; };
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!restores(p) || !mesh.vertexValid[v]) continue;
    const double m = mesh.mass[v];
    piece[p].mass += m;
    piece[p].moment += mesh.pos[v].cast<double>() * m;
    piece[p].lost += cross(scratch.shift[v].cast<double>(), vel[v].cast<double>()) * m;
  }
  std::vector<Vec3d>& center = scratch.center;
  center.assign(piece.size(), Vec3d{});
  for (std::size_t p = 0; p < piece.size(); ++p)
    if (piece[p].mass > 0.0) center[p] = piece[p].moment / piece[p].mass;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!restores(p) || !mesh.vertexValid[v]) continue;
    const double m = mesh.mass[v];
    const Vec3d r = mesh.pos[v].cast<double>() - center[p];
    addInertia(piece[p].inertia, r, m);
  }
  std::vector<Vec3d>& spin = scratch.spin;
  spin.assign(piece.size(), Vec3d{});
  for (std::size_t p = 0; p < piece.size(); ++p) {
    Mat3d inv;
    if (restores(uint32_t(p)) && invert(piece[p].inertia, inv)) spin[p] = inv * (piece[p].lost * -1.0);
  }
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!restores(p) || !mesh.vertexValid[v]) continue;
    vel[v] += cross(spin[p], mesh.pos[v].cast<double>() - center[p]).cast<float>();
  }
}

}  // namespace csmfrac
