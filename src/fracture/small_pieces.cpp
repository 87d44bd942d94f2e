// A crack through a neighbourhood refined by earlier cracks can enclose a
// handful of tets between two crack sheets (or a sheet and the surface).
// Separated, such a crumb is a piece of its own that the next frames fling
// away; the fracture looks shredded and the piece count means nothing. Here
// a crumb keeps the faces of this cut that it shares with its
// neighbours: the crack stops at it, and it stays with the side it is on.
#include "fracture/small_pieces.hpp"

#include <algorithm>
#include <set>
#include <unordered_set>

#include "mesh/face_key.hpp"

namespace csmfrac {

namespace {

struct TriLess {
  bool operator()(const Tri& a, const Tri& b) const { return a < b; }
};

// The valid tet other than `t` holding face (a, b, c), or kInvalidIndex.
uint32_t acrossFace(const TetMesh& mesh, const Csr& vertexTets, uint32_t t, uint32_t a, uint32_t b, uint32_t c) {
  for (const uint32_t* u = vertexTets.begin(a); u != vertexTets.end(a); ++u) {
    if (*u == t || !mesh.tetValid[*u]) continue;
    const Tet& o = mesh.tets[*u];
    auto has = [&o](uint32_t v) { return o[0] == v || o[1] == v || o[2] == v || o[3] == v; };
    if (has(b) && has(c)) return *u;
  }
  return kInvalidIndex;
}

}  // namespace

std::size_t keepCrumbsJoined(TetMesh& mesh, const Csr& vertexTets, std::vector<Tri>& crackFaces,
                             double minVolume) {
  if (crackFaces.empty() || !(minVolume > 0.0)) return 0;
  std::set<Tri, TriLess> crack(crackFaces.begin(), crackFaces.end());
  auto key = [](uint32_t a, uint32_t b, uint32_t c) {
    FaceKey k = sortedFaceKey(a, b, c);
    return Tri{k.a, k.b, k.c};
  };
  // Tets next to the crack, in ascending order (deterministic).
  std::vector<uint32_t> seeds;
  for (const Tri& f : crack)
    for (const uint32_t* u = vertexTets.begin(f[0]); u != vertexTets.end(f[0]); ++u) {
      if (!mesh.tetValid[*u]) continue;
      const Tet& o = mesh.tets[*u];
      auto has = [&o](uint32_t v) { return o[0] == v || o[1] == v || o[2] == v || o[3] == v; };
      if (has(f[1]) && has(f[2])) seeds.push_back(*u);
    }
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());

  std::size_t removed = 0;
  std::unordered_set<uint32_t> big;   // tets known to be in a big enough piece
  std::unordered_set<uint32_t> done;  // tets of crumbs already joined back
  for (uint32_t seed : seeds) {
    if (big.count(seed) || done.count(seed)) continue;
    std::vector<uint32_t> piece{seed};
    std::unordered_set<uint32_t> inPiece{seed};
    double volume = 0.0;
    bool joinsBig = false;
    for (std::size_t i = 0; i < piece.size() && volume < minVolume && !joinsBig; ++i) {
      const uint32_t t = piece[i];
      volume += mesh.tetRestVolume[t];
      const Tet& tet = mesh.tets[t];
      for (const auto& fi : kTetFaces) {
        const uint32_t a = tet[fi[0]], b = tet[fi[1]], c = tet[fi[2]];
        if (crack.count(key(a, b, c))) continue;
        const uint32_t n = acrossFace(mesh, vertexTets, t, a, b, c);
        if (n == kInvalidIndex || inPiece.count(n)) continue;
        if (big.count(n)) {
          joinsBig = true;
          break;
        }
        inPiece.insert(n);
        piece.push_back(n);
      }
    }
    if (joinsBig || volume >= minVolume) {
      big.insert(piece.begin(), piece.end());
      continue;
    }
    // A crumb: give back the crack faces on its boundary, untagged on both
    // sides (a later crack may follow them again).
    for (uint32_t t : piece) {
      const Tet& tet = mesh.tets[t];
      for (int f = 0; f < 4; ++f) {
        const auto& fi = kTetFaces[f];
        const uint32_t a = tet[fi[0]], b = tet[fi[1]], c = tet[fi[2]];
        if (!crack.erase(key(a, b, c))) continue;
        ++removed;
        mesh.faceTag[t][f] = FaceTag::Surface;
        const uint32_t n = acrossFace(mesh, vertexTets, t, a, b, c);
        if (n == kInvalidIndex) continue;
        for (int g = 0; g < 4; ++g) {
          const auto& gi = kTetFaces[g];
          if (key(mesh.tets[n][gi[0]], mesh.tets[n][gi[1]], mesh.tets[n][gi[2]]) == key(a, b, c))
            mesh.faceTag[n][g] = FaceTag::Surface;
        }
      }
    }
    // Joined to its neighbours now, but not known to be big: a neighbour
    // that is a crumb too is grown through it later and counts its volume.
    done.insert(piece.begin(), piece.end());
  }
  crackFaces.assign(crack.begin(), crack.end());
  return removed;
}

}  // namespace csmfrac
