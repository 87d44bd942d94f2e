// Seating (CutOptions::seat): before a plane cut splits its crossing edges,
// the end of an edge the plane cuts within seat of it moves onto the plane
// along the edge, where that keeps its tets well shaped and the outer shape
// unchanged. Edges are taken nearest end first; a vertex moves once.
#include "fracture/seat.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/face_key.hpp"

namespace csmfrac {
namespace {

// Each tet around a seated vertex keeps at least this share of its volume.
constexpr double kSeatKeepVolume = 0.3;

struct SeatMove {
  double s;  // edge parameter from v
  uint32_t v, u;
  bool operator<(const SeatMove& o) const { return s != o.s ? s < o.s : (v != o.v ? v < o.v : u < o.u); }
};

// Whether moving v to p keeps the outer shape: p lies in the plane of every
// boundary face through v (none: v is inside the mesh), and the tets around
// v keep their total volume. Inside the mesh the second always holds; on
// the boundary it fails where v leaves its side's polygon (a corner, or a
// crease whose neighbours do not line up) or where rounding p to float
// moves it off an oblique side.
bool seatKeepsShape(const TetMesh& mesh, const std::vector<uint32_t>& star, uint32_t v, const Vec3f& p,
                    double volumeBefore, double volumeAfter, bool outerSurface) {
  if (!(std::abs(volumeAfter - volumeBefore) <= 1e-9 * volumeBefore)) return false;
  // Per face through v: its uses, its vertices, and whether it is outer surface.
  std::unordered_map<FaceKey, std::array<uint32_t, 5>, FaceKeyHash> faces;
  for (uint32_t t : star) {
    const Tet& tet = mesh.tets[t];
    for (int f = 0; f < 4; ++f) {
      const auto& fi = kTetFaces[f];
      const uint32_t a = tet[fi[0]], b = tet[fi[1]], c = tet[fi[2]];
      if (a != v && b != v && c != v) continue;
      const uint32_t outer = mesh.faceTag[t][f] == FaceTag::Surface;
      auto [it, inserted] = faces.try_emplace(sortedFaceKey(a, b, c), std::array<uint32_t, 5>{0, a, b, c, outer});
      ++it->second[0];
    }
  }
  const Vec3d x = mesh.restPos[v].cast<double>(), to = p.cast<double>();
  const double tolerance = 1e-6 * norm(to - x);
  for (const auto& [key, face] : faces) {
    if (face[0] != 1) continue;  // shared by two tets around v: inside
    if (face[4] && !outerSurface) return false;
    const Vec3d a = mesh.restPos[face[1]].cast<double>(), b = mesh.restPos[face[2]].cast<double>(),
                c = mesh.restPos[face[3]].cast<double>();
    if (!(std::abs(dot(to - x, normalized(cross(b - a, c - a)))) <= tolerance)) return false;
  }
  return true;
}

bool trySeat(TetMesh& mesh, const std::vector<uint32_t>& star, const SeatMove& m, bool outerSurface,
             CutResult& result) {
  const Vec3f* x = mesh.restPos.data();
  auto lerp = [s = m.s](const Vec3f& p, const Vec3f& q) {
    return (p.cast<double>() + (q.cast<double>() - p.cast<double>()) * s).cast<float>();
  };
  const Vec3f restP = lerp(x[m.v], x[m.u]);
  std::vector<double> volumes(star.size());
  double before = 0.0, after = 0.0;
  for (std::size_t i = 0; i < star.size(); ++i) {
    Tet tet = mesh.tets[star[i]];
    Vec3f p[4];
    for (int k = 0; k < 4; ++k) p[k] = tet[k] == m.v ? restP : x[tet[k]];
    volumes[i] = signedTetVolume(p[0], p[1], p[2], p[3]);
    if (!(volumes[i] >= kSeatKeepVolume * mesh.tetRestVolume[star[i]])) return false;
    before += mesh.tetRestVolume[star[i]];
    after += volumes[i];
  }
  if (!seatKeepsShape(mesh, star, m.v, restP, before, after, outerSurface)) return false;
  // Now too, every tet around v keeps that share of its volume: where the
  // material around v is not deformed evenly (a stretched crack front), the
  // move would squash or turn over a tet the rest check passes.
  const Vec3f posP = lerp(mesh.pos[m.v], mesh.pos[m.u]);
  for (uint32_t t : star) {
    const Tet& tet = mesh.tets[t];
    Vec3f p[4], q[4];
    for (int k = 0; k < 4; ++k) {
      p[k] = mesh.pos[tet[k]];
      q[k] = tet[k] == m.v ? posP : p[k];
    }
    const double now = signedTetVolume(p[0], p[1], p[2], p[3]);
    if (!(now > 0.0) || !(signedTetVolume(q[0], q[1], q[2], q[3]) >= kSeatKeepVolume * now)) return false;
  }
  result.seatUndo.push_back({m.v, mesh.restPos[m.v], mesh.pos[m.v], mesh.vel[m.v]});
  mesh.restPos[m.v] = restP;
  mesh.pos[m.v] = posP;
  mesh.vel[m.v] = lerp(mesh.vel[m.v], mesh.vel[m.u]);
  for (std::size_t i = 0; i < star.size(); ++i) {
    result.reshapedFrom.emplace_back(star[i], mesh.tetRestVolume[star[i]]);
    mesh.tetRestVolume[star[i]] = volumes[i];
  }
  result.seatedVertices.push_back(m.v);
  return true;
}

}  // namespace

void seatVertices(TetMesh& mesh, const std::vector<uint32_t>& regionTets, const CutOptions& options,
                  std::unordered_map<uint32_t, double>& distance, std::unordered_map<uint32_t, int>& side,
                  CutResult& result) {
  if (!(options.seat > 0.0)) return;
  std::vector<SeatMove> moves;
  for (uint32_t t : regionTets) {
    if (!mesh.tetValid[t]) continue;
    const Tet& tet = mesh.tets[t];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const uint32_t a = tet[i], b = tet[j];
        if (side[a] * side[b] >= 0) continue;
        const double s = distance[a] / (distance[a] - distance[b]);
        if (s < options.seat) moves.push_back({s, a, b});
        if (1.0 - s < options.seat) moves.push_back({1.0 - s, b, a});
      }
  }
  if (moves.empty()) return;
  std::sort(moves.begin(), moves.end());
  moves.erase(std::unique(moves.begin(), moves.end(),
                          [](const SeatMove& p, const SeatMove& q) { return p.v == q.v && p.u == q.u; }),
              moves.end());
  std::vector<uint32_t> ends;
  for (const SeatMove& m : moves) ends.push_back(m.v);
  const auto incident = incidentValidTets(mesh, ends, options.vertexTets);
  const std::vector<uint8_t>* fixed = options.fixedVertices;
  for (const SeatMove& m : moves) {
    if (side[m.v] == 0 || side[m.u] == 0) continue;  // seated by an earlier move
    if (fixed && m.v < fixed->size() && (*fixed)[m.v]) continue;
    if (!trySeat(mesh, incident.at(m.v), m, options.seatOuterSurface, result)) continue;
    side[m.v] = 0;
    distance[m.v] = 0.0;
    ++result.snappedVertices;
  }
}

void undoSeats(TetMesh& mesh, CutResult& result) {
  for (auto it = result.reshapedFrom.rbegin(); it != result.reshapedFrom.rend(); ++it)
    mesh.tetRestVolume[it->first] = it->second;
  for (auto it = result.seatUndo.rbegin(); it != result.seatUndo.rend(); ++it) {
    mesh.restPos[it->vertex] = it->rest;
    mesh.pos[it->vertex] = it->pos;
    mesh.vel[it->vertex] = it->vel;
  }
  result.snappedVertices -= result.seatedVertices.size();
  result.seatedVertices.clear();
  result.seatUndo.clear();
  result.reshapedFrom.clear();
}

}  // namespace csmfrac
