// Handles (scene "handles"): which vertices they hold and where they put them.
#pragma once

#include <vector>

#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Vertices of `mesh` (valid ones, rest frame) selected by `sel`, ascending.
std::vector<uint32_t> selectVertices(const TetMesh& mesh, const Selection& sel, const std::string& handleName);

// Offset of a scripted handle at time t: linear between keyframes, held
// constant before the first and after the last.
Vec3d keyframeOffset(const std::vector<Keyframe>& keys, double timeSeconds);

}  // namespace csmfrac
