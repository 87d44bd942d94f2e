// Pieces: connected components of valid tets, where tets that share a vertex
// are connected. A union-find over vertices keeps this linear in the mesh.
#include <cstdint>
#include <limits>
#include <numeric>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

namespace {

uint32_t findRoot(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

std::vector<uint32_t> computePieces(const TetMesh& mesh, uint32_t* pieceCount) {
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> parent(mesh.vertexCount());
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    uint32_t r0 = findRoot(parent, tet[0]);
    for (int i = 1; i < 4; ++i) {
      uint32_t ri = findRoot(parent, tet[i]);
      if (ri != r0) {
        // Attach the larger root under the smaller: results do not depend on
        // the visiting order beyond the tet order itself.
        if (ri < r0) std::swap(ri, r0);
        parent[ri] = r0;
      }
    }
  }
  std::vector<uint32_t> rootPiece(mesh.vertexCount(), kNone);
  std::vector<uint32_t> tetPiece(mesh.tetCount(), kNone);
  uint32_t count = 0;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    uint32_t root = findRoot(parent, mesh.tets[t][0]);
    if (rootPiece[root] == kNone) rootPiece[root] = count++;
    tetPiece[t] = rootPiece[root];
  }
  if (pieceCount) *pieceCount = count;
  return tetPiece;
}

}  // namespace csmfrac
