// What the plane-cut tests share: region helpers and the invariants every
// cut must keep (DESIGN.md §5).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <unordered_map>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/face_key.hpp"
#include "mesh/pieces.hpp"

namespace csmfrac::test {

inline std::vector<uint32_t> allValidTets(const TetMesh& mesh) {
  std::vector<uint32_t> out;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) out.push_back(t);
  return out;
}

// Valid tets whose rest centroid lies within `radius` of `point`.
inline std::vector<uint32_t> tetsNear(const TetMesh& mesh, const Vec3d& point, double radius) {
  std::vector<uint32_t> out;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    Vec3d c{};
    for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v].cast<double>() * 0.25;
    if (norm(c - point) < radius) out.push_back(t);
  }
  return out;
}

// Every invariant a cut must keep; `label` names the cut in failures.
inline void expectInvariants(TetMesh& mesh, double volume0, double mass0, double density, const std::string& label) {
  computeRestVolumesAndMasses(mesh, density);
  EXPECT_NEAR(totalRestVolume(mesh), volume0, 1e-6 * volume0) << label;
  EXPECT_NEAR(totalMass(mesh), mass0, 1e-6 * mass0) << label;
  std::unordered_map<FaceKey, int, FaceKeyHash> faceUse;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    EXPECT_GT(mesh.tetRestVolume[t], 0.0) << label << " tet " << t;
    for (const auto& f : kTetFaces) ++faceUse[sortedFaceKey(mesh.tets[t][f[0]], mesh.tets[t][f[1]], mesh.tets[t][f[2]])];
  }
  for (const auto& [key, count] : faceUse) EXPECT_LE(count, 2) << label;
  BoundarySurface surface = extractBoundary(mesh);
  uint32_t pieces = 0;
  std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
  std::vector<double> pieceVolume(pieces, 0.0);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) pieceVolume[tetPiece[t]] += mesh.tetRestVolume[t];
  std::vector<std::vector<Tri>> pieceTris(pieces);
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) pieceTris[surface.piece[i]].push_back(surface.triangles[i]);
  for (uint32_t p = 0; p < pieces; ++p) {
    EXPECT_TRUE(isClosedOriented(pieceTris[p])) << label << " piece " << p;
    EXPECT_NEAR(enclosedVolume(mesh.restPos, pieceTris[p]), pieceVolume[p], 1e-5 * volume0) << label << " piece " << p;
  }
}

}  // namespace csmfrac::test
