// Pieces: connected components of valid tets, where tets that share a vertex
// are connected. A union-find over vertices keeps this linear in the mesh.
#include <cstdint>
#include <limits>
#include <numeric>

#include "core/union_find.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {


std::vector<uint32_t> computePieces(const TetMesh& mesh, uint32_t* pieceCount) {
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  UnionFind sets(mesh.vertexCount());
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int i = 1; i < 4; ++i) sets.unite(tet[0], tet[i]);
  }
  std::vector<uint32_t> rootPiece(mesh.vertexCount(), kNone);
  std::vector<uint32_t> tetPiece(mesh.tetCount(), kNone);
  uint32_t count = 0;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    uint32_t root = sets.find(mesh.tets[t][0]);
    if (rootPiece[root] == kNone) rootPiece[root] = count++;
    tetPiece[t] = rootPiece[root];
  }
  if (pieceCount) *pieceCount = count;
  return tetPiece;
}

}  // namespace csmfrac
