// Handles (scene "handles"): which vertices they hold and where they put them.
#pragma once

#include <vector>

#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Vertices of `mesh` (valid ones, rest frame) selected by `sel`, ascending.
std::vector<uint32_t> selectVertices(const TetMesh& mesh, const Selection& sel, const std::string& handleName);

// keyframeOffset (a keyframe path's offset at a time) is public: csmfrac/settings.hpp.

// Offset and angle (radians) of a scripted handle at time t, interpolated
// as keyframeOffset does.
struct HandlePose {
  Vec3d offset{};
  double angleRadians = 0.0;
};
HandlePose keyframePose(const std::vector<Keyframe>& keys, double timeSeconds);

// Where a scripted handle puts a vertex of rest position `rest`: turned by
// the pose's angle about `axis` (unit) through `pivot`, then offset. With
// no angle exactly rest + offset, in float as before rotations existed.
Vec3f handleTarget(const Vec3f& rest, const HandlePose& pose, const Vec3d& axis, const Vec3d& pivot);

}  // namespace csmfrac
