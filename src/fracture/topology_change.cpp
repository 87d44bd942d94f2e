// The two kernel calls that make a TopologyChange, and the bookkeeping they
// owe the caller's adjacency (see the header). The adjacency is updated
// only in the rows a cut touches: a cut costs about the size of its region,
// not of the mesh.
#include "fracture/topology_change.hpp"

#include <algorithm>
#include <unordered_map>

#include "fracture/seat.hpp"
#include "fracture/small_pieces.hpp"
#include "mesh/face_key.hpp"

namespace csmfrac {
namespace {

// A split tet's vertices lose it and gain its children; a new vertex has
// only children. Each such row: its old tets and the new ones that hold the
// vertex, valid ones only, ascending.
void updateAdjacencyAfterSplits(Csr& vertexTets, const TetMesh& mesh, const CutResult& cut) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> gained;
  for (uint32_t t : cut.newTets)
    if (mesh.tetValid[t])
      for (uint32_t v : mesh.tets[t]) gained[v].push_back(t);
  std::vector<uint32_t> rows;
  for (uint32_t t : cut.killedTets) rows.insert(rows.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (const auto& [v, tets] : gained) rows.push_back(v);
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  for (uint32_t v : rows) {
    std::vector<uint32_t> row;
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      if (mesh.tetValid[*t]) row.push_back(*t);
    auto it = gained.find(v);
    if (it != gained.end()) row.insert(row.end(), it->second.begin(), it->second.end());
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    vertexTets.setRow(v, std::move(row));
  }
}

// Each copy took some of its original's tets: the original's row is split
// by which of the two each tet now holds.
void updateAdjacencyAfterSeparation(Csr& vertexTets, const TetMesh& mesh, const SeparationResult& sep) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> copiesOf;
  for (std::size_t i = 0; i < sep.copies.size(); ++i) copiesOf[sep.copyOf[i]].push_back(sep.copies[i]);
  std::vector<uint32_t> originals;
  for (const auto& [o, copies] : copiesOf) originals.push_back(o);
  std::sort(originals.begin(), originals.end());
  for (uint32_t o : originals) {
    const std::vector<uint32_t> before(vertexTets.begin(o), vertexTets.end(o));
    auto holding = [&](uint32_t v) {
      std::vector<uint32_t> row;
      for (uint32_t t : before) {
        const Tet& tet = mesh.tets[t];
        if (tet[0] == v || tet[1] == v || tet[2] == v || tet[3] == v) row.push_back(t);
      }
      return row;
    };
    for (uint32_t c : copiesOf[o]) vertexTets.setRow(c, holding(c));
    vertexTets.setRow(o, holding(o));
  }
}

// Edge vertices: the ends of their edge. A copy: its original's parents
// (the original twice, or the edge an edge vertex came from).
std::vector<VertexParents> newVertexParents(const TopologyChange& change, std::size_t vertexCount) {
  const uint32_t first = change.firstNewVertex;
  std::vector<VertexParents> parents(vertexCount - first);
  for (std::size_t i = 0; i < change.cut.newVertices.size(); ++i)
    parents[change.cut.newVertices[i] - first] = change.cut.newVertexEdge[i];
  const SeparationResult& sep = change.separation;
  for (std::size_t i = 0; i < sep.copies.size(); ++i) {
    const uint32_t o = sep.copyOf[i];
    parents[sep.copies[i] - first] = o < first ? VertexParents{o, o} : parents[o - first];
  }
  return parents;
}

std::vector<uint32_t> changedVertices(const TetMesh& mesh, const Csr& vertexTets, const TopologyChange& change) {
  std::vector<uint32_t> changed;
  for (uint32_t t : change.cut.killedTets) changed.insert(changed.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (uint32_t t : change.cut.newTets) changed.insert(changed.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  for (const auto& [t, volume] : change.cut.reshapedFrom)
    changed.insert(changed.end(), mesh.tets[t].begin(), mesh.tets[t].end());
  const SeparationResult& sep = change.separation;
  for (std::size_t i = 0; i < sep.copies.size(); ++i) {
    changed.push_back(sep.copyOf[i]);
    const uint32_t v = sep.copies[i];
    changed.push_back(v);
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      changed.insert(changed.end(), mesh.tets[*t].begin(), mesh.tets[*t].end());
  }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

// The faces back to untagged (FaceTag::Surface, an inner face's tag) in
// every valid tet holding them.
void untagFaces(TetMesh& mesh, const Csr& vertexTets, const std::vector<Tri>& faces) {
  for (const Tri& f : faces)
    for (const uint32_t* t = vertexTets.begin(f[0]); t != vertexTets.end(f[0]); ++t) {
      if (!mesh.tetValid[*t]) continue;
      const Tet& tet = mesh.tets[*t];
      for (int k = 0; k < 4; ++k) {
        const auto& fi = kTetFaces[k];
        if (sortedFaceKey(tet[fi[0]], tet[fi[1]], tet[fi[2]]) == sortedFaceKey(f[0], f[1], f[2]))
          mesh.faceTag[*t][k] = FaceTag::Surface;
      }
    }
}

}  // namespace

TopologyChange cutRegion(TetMesh& mesh, Csr& vertexTets, const CutPlane& plane, const std::vector<uint32_t>& regionTets,
                         const CutOptions& options, FaceFallback fallback, double minPieceVolume) {
  TopologyChange change;
  change.firstNewVertex = uint32_t(mesh.vertexCount());
  change.cut = cutMesh(mesh, plane, regionTets, options);
  // A cut that only seated vertices and made no crack face changes nothing.
  const bool nothingSplit = change.cut.newVertices.empty();
  if (nothingSplit && change.cut.crackFaces.empty()) undoSeats(mesh, change.cut);
  // Only where the plane split nothing: after splits the region's tets are
  // not the ones there now.
  if (change.empty() && fallback == FaceFallback::Follow) {
    change.cut.crackFaces = crackAlongFaces(mesh, plane, regionTets);
    change.followedFaces = !change.cut.crackFaces.empty();
  }
  if (!change.cut.killedTets.empty()) updateAdjacencyAfterSplits(vertexTets, mesh, change.cut);
  keepCrumbsJoined(mesh, vertexTets, change.cut.crackFaces, minPieceVolume);
  if (nothingSplit && change.cut.crackFaces.empty()) undoSeats(mesh, change.cut);  // every face kept joined
  return change;
}

void separateCut(TetMesh& mesh, Csr& vertexTets, TopologyChange& change) {
  change.separation = separateAlongCrack(mesh, change.cut.crackFaces, &vertexTets);
  // Crack faces whose every vertex stays joined round the crack's edge (no
  // copy made) open nothing: the tets on both sides still share them. Such
  // a crack is no crack; what the cut seated goes back where it was, unless
  // edges were split (then the mesh is refined, as by any cut that
  // separates nothing).
  if (change.separation.copies.empty() && !change.cut.crackFaces.empty()) {
    untagFaces(mesh, vertexTets, change.cut.crackFaces);
    change.cut.crackFaces.clear();
    change.followedFaces = false;
    if (change.cut.newVertices.empty()) undoSeats(mesh, change.cut);
  }
  change.parents = newVertexParents(change, mesh.vertexCount());
  // Adjacency first: the changed vertices are read from it.
  if (!change.separation.copies.empty()) updateAdjacencyAfterSeparation(vertexTets, mesh, change.separation);
  change.changedVertices = changedVertices(mesh, vertexTets, change);
}

void updateMassesAt(TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> vertices, double density,
                    std::span<const double> tetDensity) {
  for (uint32_t v : vertices) {
    double m = 0.0;
    for (const uint32_t* t = vertexTets.begin(v); t != vertexTets.end(v); ++t)
      m += (tetDensity.empty() ? density : tetDensity[*t]) * mesh.tetRestVolume[*t] * 0.25;
    mesh.mass[v] = float(m);
    mesh.vertexValid[v] = m > 0.0 ? 1 : 0;
  }
}

}  // namespace csmfrac
