// Vertex -> tet and vertex -> vertex (1-ring) adjacency as compressed rows.
// The 1-ring defines the clusters (thesis §4.2, after Ijiri et al.), so it is
// built in ascending order to make cluster membership deterministic.
#include <algorithm>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

Csr buildVertexTets(const TetMesh& mesh) {
  const std::size_t nv = mesh.vertexCount();
  Csr csr;
  csr.offsets.assign(nv + 1, 0);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    for (uint32_t v : mesh.tets[t]) ++csr.offsets[v + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) csr.offsets[v + 1] += csr.offsets[v];
  csr.items.resize(csr.offsets[nv]);
  std::vector<uint32_t> cursor(csr.offsets.begin(), csr.offsets.end() - 1);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    for (uint32_t v : mesh.tets[t]) csr.items[cursor[v]++] = uint32_t(t);
  }
  return csr;
}

Csr buildOneRing(const TetMesh& mesh, const Csr& vertexTets) {
  const std::size_t nv = mesh.vertexCount();
  Csr csr;
  csr.offsets.reserve(nv + 1);
  std::vector<uint32_t> ring;
  for (std::size_t v = 0; v < nv; ++v) {
    ring.clear();
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      for (uint32_t u : mesh.tets[*t])
        if (u != v) ring.push_back(u);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    csr.items.insert(csr.items.end(), ring.begin(), ring.end());
    csr.offsets.push_back(uint32_t(csr.items.size()));
  }
  return csr;
}

std::unordered_map<uint32_t, std::vector<uint32_t>> incidentValidTets(const TetMesh& mesh,
                                                                      std::span<const uint32_t> vertices,
                                                                      const Csr* vertexTets) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> incident;
  for (uint32_t v : vertices) incident.try_emplace(v);
  if (vertices.empty()) return incident;
  if (vertexTets) {
    for (auto& [v, list] : incident)
      for (const uint32_t* t = vertexTets->begin(v); t != vertexTets->end(v); ++t)
        if (mesh.tetValid[*t]) list.push_back(*t);
    return incident;
  }
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    for (uint32_t v : mesh.tets[t]) {
      auto it = incident.find(v);
      if (it != incident.end()) it->second.push_back(t);
    }
  }
  return incident;
}

}  // namespace csmfrac
