// What the simulation keeps per vertex besides the mesh's own arrays: who
// holds it (fixed and scripted handles, the interactive grab), the external
// acceleration of force handles, and which handles selected it. One owner,
// so a cut appends to all of them in one place and a compaction renumbers
// all of them in one place.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "sim/handles.hpp"

namespace csmfrac {


struct VertexData {
  std::vector<uint8_t> pinned;           // held by a kinematic handle or the grab: the sweeps leave it
  std::vector<int32_t> kinematicHandle;  // fixed or scripted handle holding it, -1 if none
  std::vector<Vec3f> externalAccel;      // from force handles, this step
  std::vector<std::vector<uint32_t>> handleVertices;  // per handle, ascending (see World::handleVertices)
  std::vector<double> handleMass;        // per handle: mass of its valid vertices
  std::vector<Vec3d> handlePivot;        // per handle: its rotation pivot (scripted handles)
  std::vector<uint32_t> grabVertices;    // World::grab: held at grabTargets
  std::vector<Vec3f> grabTargets;
  std::vector<HandlePose> handlePose;    // scratch: this step's pose of every handle
  std::vector<uint16_t> object;          // which object of settings.objectMotions it belongs to (0 with none)

  // Selects every handle's vertices (throws naming a handle that selects
  // none) and pins those of fixed and scripted handles; a later kinematic
  // handle overrides an earlier one on shared vertices.
  void init(const TetMesh& mesh, const std::vector<HandleSpec>& handles);
  // Every vertex's object, from the objects' vertex ranges (all 0 without
  // objects). A vertex a cut adds belongs to its first parent's object.
  void setObjects(std::span<const ObjectMotion> objects, std::size_t vertexCount);
  // New vertices appended to the mesh, in order, from vertexCount() on. A
  // new vertex joins a kinematic handle, and a handle's list, that holds
  // both its parents; it is not grabbed.
  void append(std::span<const VertexParents> parents);
  // After a compaction: `oldToNew` maps every old vertex to its new id or
  // kInvalidIndex; `newCount` vertices remain.
  void remap(std::span<const uint32_t> oldToNew, std::size_t newCount);
  // handleMass from the mesh's current masses.
  void updateHandleMasses(const TetMesh& mesh);
  // Unpins the grabbed vertices that no kinematic handle holds, and forgets the grab.
  void releaseGrab();

  std::size_t vertexCount() const { return pinned.size(); }

  // What moves vertex v rigidly with others: its scripted handle's index;
  // kFixedGroup for every fixed handle (none of them moves, so what two of
  // them hold between them does not strain either); -1 for a vertex no
  // fixed or scripted handle holds (the grab, or nothing).
  static constexpr int32_t kFixedGroup = -2;
  int32_t motionGroup(uint32_t v, const std::vector<HandleSpec>& handles) const {
    const int32_t h = kinematicHandle[v];
    return h >= 0 && handles[std::size_t(h)].type == HandleSpec::Type::Fixed ? kFixedGroup : h;
  }
};

}  // namespace csmfrac
