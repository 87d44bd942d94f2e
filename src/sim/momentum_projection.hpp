// Removes the net impulse and torque of the sweep's corrections (goals - x)
// from every piece that no handle holds (see the .cpp for why).
#pragma once

#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

void projectMomentum(const TetMesh& mesh, const std::vector<uint8_t>& pinned, std::vector<Vec3f>& goals);

}  // namespace csmfrac
