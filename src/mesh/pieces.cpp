// Pieces: connected components of valid tets, where tets that share a vertex
// are connected. Every piece label in the library comes from here: the
// whole-mesh labelling (a union-find over vertices keeps it linear in the
// mesh) and the local split after a cut.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "core/union_find.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "mesh/pieces.hpp"

namespace csmfrac {

std::vector<uint32_t> computePieces(const TetMesh& mesh, uint32_t* pieceCount) {
  UnionFind sets(mesh.vertexCount());
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int i = 1; i < 4; ++i) sets.unite(tet[0], tet[i]);
  }
  std::vector<uint32_t> rootPiece(mesh.vertexCount(), kInvalidIndex);
  std::vector<uint32_t> tetPiece(mesh.tetCount(), kInvalidIndex);
  uint32_t count = 0;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    uint32_t root = sets.find(mesh.tets[t][0]);
    if (rootPiece[root] == kInvalidIndex) rootPiece[root] = count++;
    tetPiece[t] = rootPiece[root];
  }
  if (pieceCount) *pieceCount = count;
  return tetPiece;
}

void labelVertexPieces(const TetMesh& mesh, std::vector<uint32_t>& vertexPiece, uint32_t& pieceCount) {
  const std::vector<uint32_t> tetPiece = computePieces(mesh, &pieceCount);
  vertexPiece.assign(mesh.vertexCount(), kInvalidIndex);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t])
      for (uint32_t v : mesh.tets[t]) vertexPiece[v] = tetPiece[t];
}


void splitPiecesAfterCut(const TetMesh& mesh, const Csr& vertexTets, const std::vector<uint32_t>& seedsIn,
                         uint32_t piece, std::vector<uint32_t>& vertexPiece, uint32_t& pieceCount) {
  const std::size_t before = vertexPiece.size();
  vertexPiece.resize(mesh.vertexCount(), kInvalidIndex);
  for (std::size_t v = before; v < vertexPiece.size(); ++v) vertexPiece[v] = piece;

  std::vector<uint32_t> seeds;
  for (uint32_t s : seedsIn)
    if (mesh.vertexValid[s]) seeds.push_back(s);
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  if (seeds.size() < 2) return;

  const uint32_t n = uint32_t(seeds.size());
  UnionFind sets(n);
  std::unordered_map<uint32_t, uint32_t> searchOf;  // vertex -> search that reached it first
  std::vector<std::deque<uint32_t>> queue(n);
  std::vector<uint32_t> openQueues(n, 1);  // per set root: searches with vertices left
  uint32_t roots = n, openRoots = n;
  for (uint32_t i = 0; i < n; ++i) {
    auto [it, inserted] = searchOf.try_emplace(seeds[i], i);
    queue[i].push_back(seeds[i]);
    (void)it;
    (void)inserted;
  }
  auto join = [&](uint32_t a, uint32_t b) {
    a = sets.find(a);
    b = sets.find(b);
    if (a == b) return;
    const uint32_t open = openQueues[a] + openQueues[b];
    const bool wasOpenA = openQueues[a] > 0, wasOpenB = openQueues[b] > 0;
    sets.unite(a, b);
    const uint32_t r = sets.find(a);
    openQueues[r] = open;
    --roots;
    if (wasOpenA && wasOpenB) --openRoots;  // two open sets became one (a closed one cannot meet anything)
  };
  while (roots > 1 && openRoots > 1) {
    for (uint32_t i = 0; i < n && roots > 1 && openRoots > 1; ++i) {
      if (queue[i].empty()) continue;
      const uint32_t v = queue[i].front();
      queue[i].pop_front();
      for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
        for (uint32_t u : mesh.tets[*t]) {
          auto [it, inserted] = searchOf.try_emplace(u, i);
          if (inserted)
            queue[i].push_back(u);
          else if (sets.find(it->second) != sets.find(i))
            join(it->second, i);
        }
      if (queue[i].empty()) {
        const uint32_t r = sets.find(i);
        if (--openQueues[r] == 0) --openRoots;
      }
    }
  }
  if (roots == 1) return;  // every seed still in one part: the crack split nothing

  // Closed sets are whole parts; the open one (if any) keeps the label, or
  // else the set of the first seed does.
  uint32_t keeper = kInvalidIndex;
  for (uint32_t i = 0; i < n && keeper == kInvalidIndex; ++i)
    if (openQueues[sets.find(i)] > 0) keeper = sets.find(i);
  if (keeper == kInvalidIndex) keeper = sets.find(0);
  std::vector<uint32_t> label(n, kInvalidIndex);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t r = sets.find(i);
    if (r != keeper && label[r] == kInvalidIndex) label[r] = pieceCount++;
  }
  // Relabel in ascending vertex order (deterministic) every vertex a closed set reached.
  std::vector<std::pair<uint32_t, uint32_t>> reached(searchOf.begin(), searchOf.end());
  std::sort(reached.begin(), reached.end());
  for (const auto& [v, search] : reached) {
    const uint32_t r = sets.find(search);
    if (r != keeper) vertexPiece[v] = label[r];
  }
}

}  // namespace csmfrac
