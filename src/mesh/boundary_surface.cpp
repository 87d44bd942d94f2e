// Boundary extraction: a face of a valid tet is on the boundary when no other
// valid tet has the same three vertices. Faces keep the winding of kTetFaces,
// which is outward for positively oriented tets, and the tag their tet gave
// them (original surface or crack).
#include <algorithm>
#include <unordered_map>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/face_key.hpp"

namespace csmfrac {


BoundarySurface extractBoundary(const TetMesh& mesh) {
  // Count each face; the value keeps the first owner (tet * 4 + face).
  std::unordered_map<FaceKey, std::pair<uint32_t, uint32_t>, FaceKeyHash> faces;
  faces.reserve(mesh.validTetCount() * 3);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int f = 0; f < 4; ++f) {
      const auto& fi = kTetFaces[f];
      FaceKey key = sortedFaceKey(tet[fi[0]], tet[fi[1]], tet[fi[2]]);
      auto [it, inserted] = faces.try_emplace(key, uint32_t(t * 4 + f), 0u);
      ++it->second.second;
    }
  }
  std::vector<uint32_t> owners;
  owners.reserve(faces.size() / 4);
  for (const auto& [key, value] : faces)
    if (value.second == 1) owners.push_back(value.first);
  std::sort(owners.begin(), owners.end());  // deterministic order: by tet, then face

  uint32_t pieceCount = 0;
  std::vector<uint32_t> tetPiece = computePieces(mesh, &pieceCount);

  BoundarySurface surface;
  surface.triangles.reserve(owners.size());
  surface.tags.reserve(owners.size());
  surface.ownerTet.reserve(owners.size());
  surface.piece.reserve(owners.size());
  for (uint32_t owner : owners) {
    uint32_t t = owner / 4, f = owner % 4;
    const Tet& tet = mesh.tets[t];
    const auto& fi = kTetFaces[f];
    surface.triangles.push_back({tet[fi[0]], tet[fi[1]], tet[fi[2]]});
    surface.tags.push_back(mesh.faceTag[t][f]);
    surface.ownerTet.push_back(t);
    surface.piece.push_back(tetPiece[t]);
  }
  return surface;
}

double enclosedVolume(const std::vector<Vec3f>& positions, const std::vector<Tri>& triangles) {
  double sum = 0.0;
  for (const Tri& tri : triangles) {
    Vec3d a = positions[tri[0]].cast<double>();
    Vec3d b = positions[tri[1]].cast<double>();
    Vec3d c = positions[tri[2]].cast<double>();
    sum += dot(a, cross(b, c));
  }
  return sum / 6.0;
}

bool isClosedOriented(const std::vector<Tri>& triangles) {
  // Each directed edge must appear once and its reverse once.
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(triangles.size() * 3);
  for (const Tri& tri : triangles) {
    for (int e = 0; e < 3; ++e) {
      uint64_t key = (uint64_t(tri[e]) << 32) | tri[(e + 1) % 3];
      if (++directed[key] > 1) return false;
    }
  }
  for (const auto& [key, count] : directed) {
    uint64_t reverse = (key << 32) | (key >> 32);
    if (directed.find(reverse) == directed.end()) return false;
  }
  return true;
}

}  // namespace csmfrac
