// Removes the net impulse and torque of the sweep's corrections (goals - x)
// from every piece that no handle holds (see the .cpp for why).
#pragma once

#include <cstdint>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

inline constexpr uint32_t kNoPiece = UINT32_MAX;

// `vertexPiece` gives each vertex's piece (kNoPiece when in no valid tet).
void projectMomentum(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieceCount,
                     const std::vector<uint8_t>& pinned, std::vector<Vec3f>& goals);

}  // namespace csmfrac
