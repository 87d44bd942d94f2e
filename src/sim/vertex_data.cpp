// Per-vertex side data of the simulation (see the header): handles, grab,
// external accelerations, kept in step with the mesh through cuts and
// compactions.
#include "sim/vertex_data.hpp"

#include <algorithm>

#include "sim/handles.hpp"

namespace csmfrac {

void VertexData::init(const TetMesh& mesh, const std::vector<HandleSpec>& handles) {
  const std::size_t nv = mesh.vertexCount();
  pinned.assign(nv, 0);
  kinematicHandle.assign(nv, -1);
  externalAccel.assign(nv, Vec3f{});
  handleVertices.clear();
  handlePivot.clear();
  handlePose.assign(handles.size(), HandlePose{});
  for (std::size_t h = 0; h < handles.size(); ++h) {
    const HandleSpec& spec = handles[h];
    const std::string name = spec.name.empty() ? "handle" + std::to_string(h) : spec.name;
    handleVertices.push_back(selectVertices(mesh, spec.select, name));
    Vec3d centroid{};
    for (uint32_t v : handleVertices.back()) centroid += mesh.restPos[v].cast<double>();
    centroid = centroid / double(handleVertices.back().size());  // selectVertices throws on an empty selection
    handlePivot.push_back(spec.pivot ? *spec.pivot : centroid);
    if (spec.type == HandleSpec::Type::Force) continue;
    for (uint32_t v : handleVertices.back()) {
      pinned[v] = 1;
      kinematicHandle[v] = int32_t(h);
    }
  }
  updateHandleMasses(mesh);
}

void VertexData::setObjects(std::span<const ObjectMotion> objects, std::size_t vertexCount) {
  object.assign(vertexCount, 0);
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (uint32_t v = objects[i].firstVertex; v < objects[i].endVertex && v < vertexCount; ++v) object[v] = uint16_t(i);
}

void VertexData::append(std::span<const VertexParents> parents) {
  const std::size_t first = vertexCount(), nv = first + parents.size();
  object.resize(nv, 0);
  for (std::size_t v = first; v < nv; ++v) object[v] = object[parents[v - first][0]];
  pinned.resize(nv, 0);
  kinematicHandle.resize(nv, -1);
  externalAccel.resize(nv, Vec3f{});
  for (std::size_t v = first; v < nv; ++v) {
    const auto [a, b] = parents[v - first];
    if (kinematicHandle[a] >= 0 && kinematicHandle[a] == kinematicHandle[b]) {
      kinematicHandle[v] = kinematicHandle[a];
      pinned[v] = 1;
    }
  }
  for (std::vector<uint32_t>& list : handleVertices) {
    const long before = long(list.size());  // the search sees only the old, sorted part
    for (std::size_t v = first; v < nv; ++v) {
      const auto [a, b] = parents[v - first];
      if (std::binary_search(list.begin(), list.begin() + before, a) &&
          std::binary_search(list.begin(), list.begin() + before, b))
        list.push_back(uint32_t(v));
    }
  }
}

void VertexData::remap(std::span<const uint32_t> oldToNew, std::size_t newCount) {
  auto keep = [&](auto& array) {
    for (std::size_t i = 0; i < oldToNew.size(); ++i)
      if (oldToNew[i] != kInvalidIndex) array[oldToNew[i]] = array[i];
    array.resize(newCount);
  };
  keep(pinned);
  keep(object);
  keep(kinematicHandle);
  keep(externalAccel);
  for (std::vector<uint32_t>& list : handleVertices) {
    std::size_t n = 0;
    for (uint32_t v : list)
      if (oldToNew[v] != kInvalidIndex) list[n++] = oldToNew[v];
    list.resize(n);
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < grabVertices.size(); ++i) {
    if (oldToNew[grabVertices[i]] == kInvalidIndex) continue;
    grabVertices[n] = oldToNew[grabVertices[i]];
    grabTargets[n++] = grabTargets[i];
  }
  grabVertices.resize(n);
  grabTargets.resize(n);
}

void VertexData::updateHandleMasses(const TetMesh& mesh) {
  handleMass.assign(handleVertices.size(), 0.0);
  for (std::size_t h = 0; h < handleVertices.size(); ++h) {
    double m = 0.0;
    for (uint32_t v : handleVertices[h]) m += mesh.vertexValid[v] ? mesh.mass[v] : 0.0f;
    handleMass[h] = m;
  }
}

void VertexData::releaseGrab() {
  for (uint32_t v : grabVertices)
    if (v < pinned.size()) pinned[v] = kinematicHandle[v] >= 0 ? 1 : 0;
  grabVertices.clear();
  grabTargets.clear();
}

}  // namespace csmfrac
