// Momentum projection after the sweeps (DESIGN.md §5: the sweeps conserve
// linear and angular momentum).
//
// Every cluster fit conserves the linear and angular momentum of its own
// members about the positions it was given, but in a Gauss-Seidel sweep
// those positions were already moved by the clusters before it, so the
// sweep as a whole leaves a small net torque (second order in the
// correction: ~3e-5 of |L| per step on a 1%-deformed spinning object); and
// in either sweep float round-off of the goals, amplified by alpha / dt,
// drifts the impulse by ~1e-6 per sweep. We remove both from each piece
// that no handle holds: subtract the rigid motion a + w x r that carries the
// sweep's total impulse and torque. The shape correction itself is
// unchanged to first order. Pieces held by a handle exchange momentum with
// it anyway and are left alone. A force handle's load that entered the
// solve (loadShift, see World::State::applyLoadsToSolve) is not the
// sweeps' doing: corrections count from the shifted start.
#include "sim/momentum_projection.hpp"

#include "core/mat3.hpp"

namespace csmfrac {

void projectMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                     const std::vector<uint8_t>& pinned, const std::vector<Vec3f>& loadShift, std::vector<Vec3f>& goals,
                     MomentumScratch& scratch) {
  // The correction of vertex v, from where the sweeps started it.
  auto correction = [&](std::size_t v) {
    const Vec3f start = loadShift.empty() ? mesh.pos[v] : mesh.pos[v] + loadShift[v];
    return (goals[v] - start).cast<double>();
  };

  // assign() reuses the vectors' storage: no allocation once they are big enough.
  std::vector<MomentumScratch::Sums>& piece = scratch.piece;
  piece.assign(pieceCount, MomentumScratch::Sums{});
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex) continue;
    piece[p].held = piece[p].held || pinned[v];
    double m = mesh.mass[v];
    piece[p].mass += m;
    piece[p].moment += mesh.pos[v].cast<double>() * m;
    piece[p].impulse += correction(v) * m;
  }
  std::vector<Vec3d>& center = scratch.center;
  std::vector<Vec3d>& torque = scratch.torque;
  std::vector<Mat3d>& inertia = scratch.inertia;
  center.assign(pieceCount, Vec3d{});
  torque.assign(pieceCount, Vec3d{});
  inertia.assign(pieceCount, Mat3d::zero());
  for (uint32_t p = 0; p < pieceCount; ++p) center[p] = piece[p].mass > 0.0 ? piece[p].moment / piece[p].mass : Vec3d{};
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex || piece[p].held) continue;
    double m = mesh.mass[v];
    Vec3d r = mesh.pos[v].cast<double>() - center[p];
    torque[p] += cross(r, correction(v)) * m;
    double rr = dot(r, r);
    inertia[p] += Mat3d::diagonal(rr * m, rr * m, rr * m);
    Mat3d outer = Mat3d::zero();
    outer.addOuter(r * (-m), r);
    inertia[p] += outer;
  }
  std::vector<Vec3d>& shift = scratch.shift;
  std::vector<Vec3d>& spin = scratch.spin;
  std::vector<uint8_t>& apply = scratch.apply;
  shift.assign(pieceCount, Vec3d{});
  spin.assign(pieceCount, Vec3d{});
  apply.assign(pieceCount, 0);
  for (uint32_t p = 0; p < pieceCount; ++p) {
    Mat3d inv;
    if (piece[p].held || !(piece[p].mass > 0.0) || !invert(inertia[p], inv)) continue;
    shift[p] = piece[p].impulse / piece[p].mass;
    spin[p] = inv * torque[p];
    apply[p] = 1;
  }
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    uint32_t p = vertexPiece[v];
    if (p == kInvalidIndex || !apply[p]) continue;
    Vec3d r = mesh.pos[v].cast<double>() - center[p];
    goals[v] = (goals[v].cast<double>() - shift[p] - cross(spin[p], r)).cast<float>();
  }
}

}  // namespace csmfrac
