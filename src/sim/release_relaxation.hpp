// The step after a cut (fracture.recoil, the robust-fracture issue): how the
// pieces a cut split spring back. Before it, the material on both sides of
// the crack was stretched; after it, their rebuilt clusters pull it back,
// and the thesis's update would turn that whole pull into speed in one
// step (a crack face 0.1 m from its rest shape leaves at 5.4 m/s). Here
// only `recoil` of the released pull becomes speed; the rest moves the
// vertex straight to where the pull takes it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Per piece and per vertex, kept between steps so a step allocates nothing.
struct ReleaseScratch {
  struct Piece {
    bool held = false;      // holds a pinned vertex
    bool released = false;  // holds a seed
    bool loaded = false;    // free, released, and a force handle pulls some of it
    Vec3d lost{};           // angular momentum the moves took, sum m shift x v
  };
  std::vector<Piece> piece;
  bool freeReleased(uint32_t p) const { return p != kInvalidIndex && piece[p].released && !piece[p].held; }
  // Per free released piece, at the positions of the last call that set
  // them: mass, centre and inertia about the centre.
  std::vector<double> mass;
  std::vector<Vec3d> center;
  std::vector<Mat3d> inertia;
  // Per loaded piece: the rigid acceleration the force handles give it,
  // linear and angular about its centre; per free released piece, the spin
  // that gives back the angular momentum its moves took.
  std::vector<Vec3d> loadLinear, loadAngular, spin;
  std::vector<Vec3f> shift;  // per vertex: its move this step, zero where not released
};

// Before the velocity update, with current piece labels: every free vertex
// of a piece that holds one of `seeds` (the vertices the last step's cuts
// touched) is released. The part of its goal pull p = alpha (g - x) / dt
// that the cut released: in a piece no handle holds, all of it (the
// momentum projection left that pull no net impulse or torque) but what
// carries the force handles' load through it (a free piece that a force
// pulls at one end accelerates as a whole because its pull takes
// (A + dW x r - accel) dt to every vertex, A and dW the rigid motion the
// load gives it; that part stays in its velocity); in a held piece, what
// is beyond holding up gravity and the force handles (a piece hanging at
// rest needs p = -(gravity + accel) dt, and that part stays). With
// `loadsInGoals` the force handles' loads entered the solve and are in p
// already (accel then only says which pieces are loaded). Writes the move (1 - recoil) * released * dt into
// scratch.shift (zero for every other vertex); the caller takes
// p - shift / dt into the velocity and adds shift to the position.
void splitReleasedPull(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                       const std::vector<uint8_t>& pinned, const std::vector<uint32_t>& seeds,
                       const std::vector<Vec3f>& goals, const Vec3f& gravity, const std::vector<Vec3f>& accel,
                       bool loadsInGoals, float alphaOverDt, float dt, float recoil, ReleaseScratch& scratch);

// After the positions moved: every free piece that was released gets back,
// as a spin about its centre, the angular momentum its moves took (a
// spinning piece that contracts spins up, as it would).
void restoreAngularMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, std::vector<Vec3f>& vel,
                            ReleaseScratch& scratch);

}  // namespace csmfrac
