// Removes the net impulse and torque of the sweep's corrections (goals - x)
// from every piece that no handle holds (see the .cpp for why).
#pragma once

#include <cstdint>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {


// Per-piece sums, kept between steps so a step allocates nothing.
struct MomentumScratch {
  struct Sums {
    double mass = 0.0;
    Vec3d moment{}, impulse{};
    bool held = false;
  };
  std::vector<Sums> piece;
  std::vector<Vec3d> center, torque, shift, spin;
  std::vector<Mat3d> inertia;
  std::vector<uint8_t> apply;
};

// `vertexPiece` gives each vertex's piece (kInvalidIndex when in no valid tet).
// `loadShift`: per vertex, how far a load moved it before the sweeps (empty:
// nowhere); the sweeps' corrections count from there.
void projectMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                     const std::vector<uint8_t>& pinned, const std::vector<Vec3f>& loadShift, std::vector<Vec3f>& goals,
                     MomentumScratch& scratch);

}  // namespace csmfrac
