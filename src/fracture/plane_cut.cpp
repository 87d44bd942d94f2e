// Plane cut of a tet mesh (thesis §5.1–5.3), done in the rest frame so that
// every decision is made once, on geometry that never distorts.
//
// 1. Classify the region's vertices by signed distance to the plane; seat
//    (CutOptions::seat, fracture/seat.cpp) the ends of edges cut near them
//    onto the plane, then snap (CutOptions::snap) so no edge is cut next to
//    its ends.
// 2. Every region edge whose ends are strictly on opposite sides gets one new
//    vertex (thesis §5.2: shared by every tet on the edge, so the crack is
//    continuous). Edges are split one at a time in sorted order, each in
//    every valid tet that holds it at that moment, inside the region or not:
//    the mesh stays conforming. Bisecting tet (a, b, c, d) at m on edge ab
//    gives (a, m, c, d) and (m, b, c, d), both positive. A 1|3 tet becomes 4
//    tets and a 2|2 tet 6, and afterwards no tet has vertices strictly on
//    both sides, so the plane is tiled by faces.
// 3. Crack faces: faces with all three vertices on the plane, shared by two
//    region tets on opposite sides. Both tets tag that face FaceTag::Crack.
#include "fracture/plane_cut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "fracture/seat.hpp"
#include "mesh/face_key.hpp"

namespace csmfrac {

namespace {

uint64_t edgeKey(uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

int indexOf(const Tet& t, uint32_t v) {
  for (int i = 0; i < 4; ++i)
    if (t[i] == v) return i;
  return -1;
}

uint32_t appendTet(TetMesh& mesh, const Tet& tet, const std::array<FaceTag, 4>& tags) {
  const Vec3f* x = mesh.restPos.data();
  mesh.tets.push_back(tet);
  mesh.tetRestVolume.push_back(signedTetVolume(x[tet[0]], x[tet[1]], x[tet[2]], x[tet[3]]));
  mesh.tetValid.push_back(1);
  mesh.faceTag.push_back(tags);
  return uint32_t(mesh.tets.size() - 1);
}

// What the phases of one cut share.
struct CutWork {
  std::unordered_map<uint32_t, double> distance;  // signed rest distance to the plane, per region vertex
  std::unordered_map<uint32_t, int> side;         // -1, +1, or 0: on the plane (snapped or new)
  std::unordered_set<uint32_t> region;            // region tets, and the children of split ones
  // Valid tets around every crossing-edge end, kept current while splitting
  // (the tets holding edge ab are those incident to both a and b).
  std::unordered_map<uint32_t, std::vector<uint32_t>> incident;
};

// 1. Signed distances and sides of the region's vertices; a vertex within
// snap of its shortest region edge is on the plane.
void classifyVertices(const TetMesh& mesh, const CutPlane& plane, const std::vector<uint32_t>& regionTets, double snap,
                      CutWork& work, CutResult& result) {
  std::unordered_map<uint32_t, double> shortestEdge;
  for (uint32_t t : regionTets) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        double len = norm(mesh.restPos[tet[i]].cast<double>() - mesh.restPos[tet[j]].cast<double>());
        for (uint32_t v : {tet[i], tet[j]}) {
          auto [it, inserted] = shortestEdge.try_emplace(v, len);
          if (!inserted) it->second = std::min(it->second, len);
        }
      }
  }
  for (const auto& [v, edge] : shortestEdge) {
    double d = plane.distance(mesh.restPos[v].cast<double>());
    work.distance[v] = d;
    if (std::abs(d) <= snap * edge) {
      work.side[v] = 0;
      if (d != 0.0) ++result.snappedVertices;
    } else {
      work.side[v] = d > 0.0 ? 1 : -1;
    }
  }
}

// 2. Crossing edges of region tets, in sorted order. An edge the plane
// would cut within `snap` of one end puts that end on the plane instead
// (relative to this edge: the vertex test above is relative to its
// shortest edge, which a refined neighbourhood can make tiny), so no edge
// parameter comes near 0 or 1 and no sliver tet is made.
std::vector<uint64_t> crossingEdges(const TetMesh& mesh, const std::vector<uint32_t>& regionTets, double snap,
                                    CutWork& work, CutResult& result) {
  std::vector<uint64_t> crossing;
  std::unordered_map<uint32_t, int>& side = work.side;
  for (bool changed = true; changed;) {
    changed = false;
    crossing.clear();
    for (uint32_t t : regionTets) {
      if (!mesh.tetValid[t]) continue;
      const Tet& tet = mesh.tets[t];
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (side[tet[i]] * side[tet[j]] < 0) crossing.push_back(edgeKey(tet[i], tet[j]));
    }
    std::sort(crossing.begin(), crossing.end());
    crossing.erase(std::unique(crossing.begin(), crossing.end()), crossing.end());
    for (uint64_t e : crossing) {
      const uint32_t a = uint32_t(e >> 32), b = uint32_t(e & 0xffffffffu);
      if (side[a] == 0 || side[b] == 0) continue;  // snapped by an earlier edge this pass
      const double s = work.distance[a] / (work.distance[a] - work.distance[b]);
      if (s >= snap && s <= 1.0 - snap) continue;
      side[s < snap ? a : b] = 0;
      ++result.snappedVertices;
      changed = true;
    }
  }
  return crossing;
}

// In float, a new vertex in a tiny, thin tet can round to the wrong side of
// a face; such an edge is left whole (in every tet, so the mesh stays
// conforming) rather than make an inverted tet.
bool splitKeepsTetsPositive(const TetMesh& mesh, const std::vector<uint32_t>& holders, uint32_t a, uint32_t b,
                            uint32_t m, const Vec3f& restM) {
  bool positive = true;
  for (uint32_t t : holders) {
    Tet t1 = mesh.tets[t], t2 = mesh.tets[t];
    t1[indexOf(t1, b)] = m;
    t2[indexOf(t2, a)] = m;
    for (const Tet& sub : {t1, t2}) {
      Vec3f x[4];
      for (int k = 0; k < 4; ++k) x[k] = sub[k] == m ? restM : mesh.restPos[sub[k]];
      positive = positive && signedTetVolume(x[0], x[1], x[2], x[3]) > 0.0;
    }
  }
  return positive;
}

// Splits edge ab at the plane in every valid tet holding it.
void splitEdge(TetMesh& mesh, uint32_t a, uint32_t b, CutWork& work, CutResult& result) {
  const double da = work.distance[a], db = work.distance[b];
  const double s = da / (da - db);  // in (0, 1): a and b are strictly apart
  const uint32_t m = uint32_t(mesh.vertexCount());
  auto lerp = [s](const Vec3f& p, const Vec3f& q) {
    return (p.cast<double>() + (q.cast<double>() - p.cast<double>()) * s).cast<float>();
  };
  const Vec3f restM = lerp(mesh.restPos[a], mesh.restPos[b]);
  std::vector<uint32_t> holders;
  for (uint32_t t : work.incident[a])
    if (mesh.tetValid[t] && indexOf(mesh.tets[t], b) >= 0) holders.push_back(t);
  std::sort(holders.begin(), holders.end());
  if (!splitKeepsTetsPositive(mesh, holders, a, b, m, restM)) {
    ++result.skippedEdges;
    return;
  }
  mesh.restPos.push_back(restM);
  mesh.pos.push_back(lerp(mesh.pos[a], mesh.pos[b]));
  mesh.vel.push_back(lerp(mesh.vel[a], mesh.vel[b]));
  mesh.mass.push_back(0.0f);
  mesh.vertexValid.push_back(1);
  result.newVertices.push_back(m);
  result.newVertexEdge.push_back({a, b});
  work.side[m] = 0;

  std::vector<uint32_t>& mIncident = work.incident[m];
  for (uint32_t t : holders) {
    const Tet tet = mesh.tets[t];
    const std::array<FaceTag, 4> tags = mesh.faceTag[t];
    const int ia = indexOf(tet, a), ib = indexOf(tet, b);
    Tet t1 = tet, t2 = tet;
    t1[ib] = m;  // keeps a
    t2[ia] = m;  // keeps b
    std::array<FaceTag, 4> tags1 = tags, tags2 = tags;
    tags1[ia] = FaceTag::Surface;  // the new inner face (m, c, d)
    tags2[ib] = FaceTag::Surface;
    mesh.tetValid[t] = 0;
    result.killedTets.push_back(t);
    const uint32_t n1 = appendTet(mesh, t1, tags1);
    const uint32_t n2 = appendTet(mesh, t2, tags2);
    result.newTets.push_back(n1);
    result.newTets.push_back(n2);
    if (work.region.count(t)) {
      work.region.insert(n1);
      work.region.insert(n2);
    }
    for (uint32_t u : tet) {
      auto it = work.incident.find(u);
      if (it == work.incident.end()) continue;
      std::vector<uint32_t>& list = it->second;
      list.erase(std::remove(list.begin(), list.end(), t), list.end());
      if (u != b) list.push_back(n1);
      if (u != a) list.push_back(n2);
    }
    mIncident.push_back(n1);
    mIncident.push_back(n2);
  }
}

// 3. Crack faces between region tets on opposite sides of the plane.
void tagCrackFaces(TetMesh& mesh, CutWork& work, CutResult& result) {
  struct FaceUse {
    uint32_t tet;
    int face;
    int side;
  };
  std::unordered_map<uint32_t, int>& side = work.side;
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> planeFaces;
  std::vector<uint32_t> regionNow(work.region.begin(), work.region.end());
  std::sort(regionNow.begin(), regionNow.end());
  for (uint32_t t : regionNow) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    int lo = 0, hi = 0;
    for (uint32_t v : tet) {
      lo = std::min(lo, side[v]);
      hi = std::max(hi, side[v]);
    }
    if (lo < 0 && hi > 0) continue;  // still spans the plane (an edge was left whole)
    if (lo == 0 && hi == 0) continue;  // every vertex snapped: no side to be on
    const int tetSide = lo + hi;
    for (int f = 0; f < 4; ++f) {
      if (side[tet[f]] == 0) continue;  // the face opposite f is on the plane only if f is off it
      const auto& fi = kTetFaces[f];
      if (side[tet[fi[0]]] != 0 || side[tet[fi[1]]] != 0 || side[tet[fi[2]]] != 0) continue;
      FaceKey key = sortedFaceKey(tet[fi[0]], tet[fi[1]], tet[fi[2]]);
      auto [it, inserted] = planeFaces.try_emplace(key, FaceUse{t, f, tetSide});
      if (inserted || it->second.side == tetSide) continue;
      mesh.faceTag[t][f] = FaceTag::Crack;
      mesh.faceTag[it->second.tet][it->second.face] = FaceTag::Crack;
      result.crackFaces.push_back({key.a, key.b, key.c});
    }
  }
  std::sort(result.crackFaces.begin(), result.crackFaces.end());
}

}  // namespace

CutResult cutMesh(TetMesh& mesh, const CutPlane& plane, const std::vector<uint32_t>& regionTets,
                  const CutOptions& options) {
  CutResult result;
  CutWork work;
  classifyVertices(mesh, plane, regionTets, options.snap, work, result);
  seatVertices(mesh, regionTets, options, work.distance, work.side, result);
  const std::vector<uint64_t> crossing = crossingEdges(mesh, regionTets, options.snap, work, result);
  result.splitEdges = crossing.size();
  work.region.insert(regionTets.begin(), regionTets.end());
  std::vector<uint32_t> ends;
  for (uint64_t e : crossing) ends.insert(ends.end(), {uint32_t(e >> 32), uint32_t(e & 0xffffffffu)});
  work.incident = incidentValidTets(mesh, ends, options.vertexTets);
  for (uint64_t e : crossing) splitEdge(mesh, uint32_t(e >> 32), uint32_t(e & 0xffffffffu), work, result);
  tagCrackFaces(mesh, work, result);
  return result;
}

std::vector<Tri> crackAlongFaces(TetMesh& mesh, const CutPlane& plane, const std::vector<uint32_t>& regionTets) {
  struct FaceUse {
    uint32_t tet;
    int face;
    bool positive;
  };
  std::vector<uint32_t> region(regionTets);
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  std::unordered_map<FaceKey, FaceUse, FaceKeyHash> faces;
  std::vector<Tri> crack;
  for (uint32_t t : region) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    Vec3d centroid{};
    for (uint32_t v : tet) centroid += mesh.restPos[v].cast<double>();
    const bool positive = plane.distance(centroid * 0.25) >= 0.0;
    for (int f = 0; f < 4; ++f) {
      const auto& fi = kTetFaces[f];
      FaceKey key = sortedFaceKey(tet[fi[0]], tet[fi[1]], tet[fi[2]]);
      auto [it, inserted] = faces.try_emplace(key, FaceUse{t, f, positive});
      if (inserted || it->second.positive == positive) continue;
      mesh.faceTag[t][f] = FaceTag::Crack;
      mesh.faceTag[it->second.tet][it->second.face] = FaceTag::Crack;
      crack.push_back({key.a, key.b, key.c});
    }
  }
  std::sort(crack.begin(), crack.end());
  return crack;
}

}  // namespace csmfrac
