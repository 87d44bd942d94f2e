#include "fracture/compaction.hpp"

namespace csmfrac {

CompactionMap compactMesh(TetMesh& mesh) {
  CompactionMap map;
  map.vertex.assign(mesh.vertexCount(), kInvalidIndex);
  map.tet.assign(mesh.tetCount(), kInvalidIndex);
  uint32_t nv = 0, nt = 0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.vertexValid[v]) map.vertex[v] = nv++;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) map.tet[t] = nt++;

  auto keep = [](auto& array, const std::vector<uint32_t>& remap, uint32_t count) {
    for (std::size_t i = 0; i < remap.size(); ++i)
      if (remap[i] != kInvalidIndex) array[remap[i]] = array[i];
    array.resize(count);
  };
  keep(mesh.restPos, map.vertex, nv);
  keep(mesh.pos, map.vertex, nv);
  keep(mesh.vel, map.vertex, nv);
  keep(mesh.mass, map.vertex, nv);
  keep(mesh.vertexValid, map.vertex, nv);
  keep(mesh.tets, map.tet, nt);
  keep(mesh.tetRestVolume, map.tet, nt);
  keep(mesh.tetValid, map.tet, nt);
  keep(mesh.faceTag, map.tet, nt);
  for (Tet& tet : mesh.tets)
    for (uint32_t& v : tet) v = map.vertex[v];  // valid tets only hold valid vertices
  return map;
}

}  // namespace csmfrac
