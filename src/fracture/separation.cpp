// Separation by vertex duplication. Components are found per crack vertex
// with a small union-find over its incident tets; two tets are joined when
// they share a face through the vertex that is not a crack face. Vertices
// are processed in ascending order and copies replace the vertex only in
// their component's tets, so later vertices see the faces already opened
// (a face holding a copy no longer matches its partner across the crack).
#include "fracture/separation.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "core/union_find.hpp"
#include "mesh/face_key.hpp"

namespace csmfrac {

namespace {

using CrackSet = std::unordered_set<FaceKey, FaceKeyHash>;

// Components of `tets` (ascending ids) joined through shared faces that hold
// both a and b and are not crack faces; a == b gives the components around
// one vertex, a != b those around an edge. Returns a label per tet.
std::vector<uint32_t> componentsThroughFaces(const TetMesh& mesh, const std::vector<uint32_t>& tets, uint32_t a,
                                             uint32_t b, const CrackSet& crack) {
  UnionFind sets(tets.size());
  std::unordered_map<FaceKey, uint32_t, FaceKeyHash> seen;  // face -> first local tet holding it
  for (uint32_t i = 0; i < tets.size(); ++i) {
    const Tet& tet = mesh.tets[tets[i]];
    for (int f = 0; f < 4; ++f) {
      if (tet[f] == a || tet[f] == b) continue;  // the face opposite a or b does not hold it
      const auto& fi = kTetFaces[f];
      FaceKey key = sortedFaceKey(tet[fi[0]], tet[fi[1]], tet[fi[2]]);
      if (crack.count(key)) continue;
      auto [it, inserted] = seen.try_emplace(key, i);
      if (!inserted) sets.unite(it->second, i);
    }
  }
  std::vector<uint32_t> labels(tets.size());
  for (uint32_t i = 0; i < tets.size(); ++i) labels[i] = sets.find(i);
  return labels;
}

uint32_t labelOf(const std::vector<uint32_t>& tets, const std::vector<uint32_t>& labels, uint32_t tet) {
  auto it = std::lower_bound(tets.begin(), tets.end(), tet);
  return labels[std::size_t(it - tets.begin())];
}

// Where two crack sheets end on a common edge, the tets around that edge
// can fall apart while each end vertex stays connected the long way round:
// separating would leave a boundary edge shared by four faces. Such crack
// faces are glued back (the crack stops one edge short there) until every
// edge either stays whole or has an end vertex that is split.
void gluePinchedEdges(const TetMesh& mesh, const std::vector<uint32_t>& crackVertices,
                      std::unordered_map<uint32_t, std::vector<uint32_t>>& incident, CrackSet& crack) {
  for (bool changed = true; changed;) {
    changed = false;
    std::unordered_map<uint32_t, std::vector<uint32_t>> labels;
    for (uint32_t v : crackVertices) labels[v] = componentsThroughFaces(mesh, incident[v], v, v, crack);
    std::vector<std::array<uint32_t, 2>> edges;
    for (const FaceKey& f : crack) {
      edges.push_back({f.a, f.b});
      edges.push_back({f.a, f.c});
      edges.push_back({f.b, f.c});
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<FaceKey> glue;
    for (const auto& [a, b] : edges) {
      std::vector<uint32_t> around;
      const std::vector<uint32_t>& ta = incident[a];
      for (uint32_t t : incident[b])
        if (std::binary_search(ta.begin(), ta.end(), t)) around.push_back(t);
      std::vector<uint32_t> edgeLabels = componentsThroughFaces(mesh, around, a, b, crack);
      std::vector<uint32_t> reps;
      for (uint32_t i = 0; i < around.size(); ++i)
        if (edgeLabels[i] == i) reps.push_back(around[i]);
      bool pinched = false;
      for (std::size_t i = 0; i < reps.size() && !pinched; ++i)
        for (std::size_t j = i + 1; j < reps.size() && !pinched; ++j)
          pinched = labelOf(ta, labels[a], reps[i]) == labelOf(ta, labels[a], reps[j]) &&
                    labelOf(incident[b], labels[b], reps[i]) == labelOf(incident[b], labels[b], reps[j]);
      if (!pinched) continue;
      for (const FaceKey& f : crack)
        if ((f.a == a || f.b == a || f.c == a) && (f.a == b || f.b == b || f.c == b)) glue.push_back(f);
    }
    for (const FaceKey& f : glue) changed = crack.erase(f) > 0 || changed;
  }
}

// The component of v's tets holding the smallest tet keeps v; every other
// component gets a copy of it.
void splitVertex(TetMesh& mesh, uint32_t v, const std::vector<uint32_t>& tets, const CrackSet& crack,
                 SeparationResult& result) {
  std::vector<uint32_t> parent = componentsThroughFaces(mesh, tets, v, v, crack);
  std::unordered_map<uint32_t, uint32_t> copyOfRoot;
  const uint32_t keeper = parent[0];
  for (uint32_t i = 0; i < tets.size(); ++i) {
    uint32_t root = parent[i];
    if (root == keeper) continue;
    auto [it, inserted] = copyOfRoot.try_emplace(root, 0u);
    if (inserted) {
      it->second = uint32_t(mesh.vertexCount());
      mesh.restPos.push_back(mesh.restPos[v]);
      mesh.pos.push_back(mesh.pos[v]);
      mesh.vel.push_back(mesh.vel[v]);
      mesh.mass.push_back(0.0f);
      mesh.vertexValid.push_back(1);
      result.copies.push_back(it->second);
      result.copyOf.push_back(v);
    }
    Tet& tet = mesh.tets[tets[i]];
    for (uint32_t& u : tet)
      if (u == v) u = it->second;
  }
}

}  // namespace

SeparationResult separateAlongCrack(TetMesh& mesh, const std::vector<Tri>& crackFaces, const Csr* vertexTets) {
  SeparationResult result;
  if (crackFaces.empty()) return result;
  CrackSet crack;
  std::vector<uint32_t> crackVertices;
  for (const Tri& f : crackFaces) {
    crack.insert(sortedFaceKey(f[0], f[1], f[2]));
    crackVertices.insert(crackVertices.end(), f.begin(), f.end());
  }
  std::sort(crackVertices.begin(), crackVertices.end());
  crackVertices.erase(std::unique(crackVertices.begin(), crackVertices.end()), crackVertices.end());
  std::unordered_map<uint32_t, std::vector<uint32_t>> incident = incidentValidTets(mesh, crackVertices, vertexTets);
  gluePinchedEdges(mesh, crackVertices, incident, crack);
  result.crackFaces = crack.size();
  for (uint32_t v : crackVertices) splitVertex(mesh, v, incident[v], crack, result);  // tets ascending
  return result;
}

}  // namespace csmfrac
