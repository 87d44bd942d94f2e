// World invariants (see the header). They were the fracture tests' own
// checks; they live here so that a long run (the soak) can hold every
// checkpoint to exactly what the tests hold the shipped scenes to. A failed
// check names the first element at fault, not a count: that is what one
// starts debugging from.
#include "world/world_invariants.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "world/world_internal.hpp"

namespace csmfrac {

namespace {

std::string conservation(const char* what, double now, double initial) {
  if (std::abs(now - initial) <= kConservationTolerance * std::abs(initial)) return {};
  char text[160];
  std::snprintf(text, sizeof text, "%s %.9g is not the %.9g it was as loaded (relative %.2g, allowed %.0e)", what, now,
                initial, initial != 0.0 ? (now - initial) / initial : 0.0, kConservationTolerance);
  return text;
}

std::string restVolumesAndFinite(const World& world) {
  const TetMesh& mesh = world.mesh();
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t] && !(mesh.tetRestVolume[t] > 0.0))
      return "tet " + std::to_string(t) + " has rest volume " + std::to_string(mesh.tetRestVolume[t]);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (mesh.vertexValid[v] && !(isFinite(world.positions()[v]) && isFinite(world.velocities()[v])))
      return "vertex " + std::to_string(v) + " has a non-finite position or velocity";
  return {};
}

// Stable ids: one per piece number, each a piece of the history that has
// not broken, and every piece of the history that has not broken is one.
std::string pieceIds(const World& world) {
  const std::span<const uint32_t> ids = world.pieceIds();
  const std::span<const PieceRecord> history = world.pieceHistory();
  if (ids.size() != world.pieceCount())
    return std::to_string(ids.size()) + " piece ids for " + std::to_string(world.pieceCount()) + " pieces";
  std::vector<uint8_t> seen(history.size(), 0);
  for (uint32_t id : ids) {
    if (id >= history.size() || history[id].id != id || history[id].brokenStep >= 0 || seen[id])
      return "piece id " + std::to_string(id) + " is not one unbroken piece of the history";
    seen[id] = 1;
  }
  for (const PieceRecord& r : history)
    if (r.brokenStep < 0 && !seen[r.id]) return "piece " + std::to_string(r.id) + " has not broken but has no number";
  return {};
}

// The world keeps its piece labels through cuts without relabelling; they
// must give computePieces' partition: one label per piece, a different one
// for each.
std::string pieceLabels(const World& world, const std::vector<uint32_t>& tetPiece, uint32_t pieces) {
  const TetMesh& mesh = world.mesh();
  if (pieces != world.pieceCount())
    return "the world counts " + std::to_string(world.pieceCount()) + " pieces, the mesh has " + std::to_string(pieces);
  const std::span<const uint32_t> label = world.vertexPieces();
  std::vector<uint32_t> labelOfPiece(pieces, kInvalidIndex), pieceOfLabel(pieces, kInvalidIndex);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    const uint32_t p = tetPiece[t];
    for (uint32_t v : mesh.tets[t]) {
      if (label[v] >= pieces) return "vertex " + std::to_string(v) + " of tet " + std::to_string(t) + " has no piece";
      if (labelOfPiece[p] == kInvalidIndex) labelOfPiece[p] = label[v];
      if (pieceOfLabel[label[v]] == kInvalidIndex) pieceOfLabel[label[v]] = p;
      if (labelOfPiece[p] != label[v] || pieceOfLabel[label[v]] != p)
        return "vertex " + std::to_string(v) + " has piece label " + std::to_string(label[v]) +
               ", which is not the label of its piece";
    }
  }
  return pieceIds(world);
}

// Clusters are rebuilt from connectivity after every cut, so none spans a crack.
std::string clustersInOnePiece(const World& world, const std::vector<uint32_t>& tetPiece) {
  const TetMesh& mesh = world.mesh();
  std::vector<uint32_t> vertexPiece(mesh.vertexCount(), kInvalidIndex);
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t])
      for (uint32_t v : mesh.tets[t]) vertexPiece[v] = tetPiece[t];
  const ClusterSet& cs = clusterSetOf(world);
  for (uint32_t c = 0; c < cs.size(); ++c) {
    if (!cs.valid[c]) continue;
    for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s)
      if (vertexPiece[cs.memberVertex[s]] != vertexPiece[cs.centerVertex[c]])
        return "cluster " + std::to_string(c) + " has member vertex " + std::to_string(cs.memberVertex[s]) +
               " in another piece than its centre";
  }
  return {};
}

std::string cracksAndClosedPieces(const World& world, uint32_t pieces) {
  for (const FractureEvent& e : world.fractureLog())
    if (e.crackFaces == 0) return "the fracture event of step " + std::to_string(e.step) + " opened no crack face";
  const BoundarySurface& surface = world.surface();
  std::map<uint32_t, std::vector<Tri>> byPiece;  // by stable id
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) byPiece[surface.piece[i]].push_back(surface.triangles[i]);
  if (byPiece.size() != pieces)
    return "the surface has " + std::to_string(byPiece.size()) + " piece ids, the mesh " + std::to_string(pieces) + " pieces";
  for (const auto& [id, tris] : byPiece)
    if (!isClosedOriented(tris)) return "the boundary of piece " + std::to_string(id) + " is not closed and oriented";
  return {};
}

}  // namespace

InvariantBaseline invariantBaseline(const World& world) {
  return {totalRestVolume(world.mesh()), totalMass(world.mesh())};
}

std::string brokenInvariant(const World& world, const InvariantBaseline& baseline) {
  const TetMesh& mesh = world.mesh();
  std::string broken = conservation("rest volume", totalRestVolume(mesh), baseline.restVolume);
  if (broken.empty()) broken = conservation("mass", totalMass(mesh), baseline.mass);
  if (broken.empty()) broken = restVolumesAndFinite(world);
  if (!broken.empty()) return broken;
  uint32_t pieces = 0;
  const std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
  broken = pieceLabels(world, tetPiece, pieces);
  if (broken.empty()) broken = clustersInOnePiece(world, tetPiece);
  if (broken.empty()) broken = cracksAndClosedPieces(world, pieces);
  return broken;
}

}  // namespace csmfrac
