// Contact between pieces (see the header).
#include "sim/piece_contact.hpp"

#include <algorithm>
#include <cmath>

namespace csmfrac {

namespace {

// An item whose box covers more cells than this along an axis (a coarse
// tet among fine ones, a tet stretched into a strand) is not hashed but
// kept in CellHash::large, which every query also looks at.
constexpr int kMaxCellsPerAxis = 4;

// The cell of x, held to +-2^30 (a vertex flung to 1e30 m, or a NaN, must
// not overflow an int or loop over the whole line).
int cellOf(float x, float cell) {
  const double c = std::floor(double(x) / double(cell));
  return c >= -1073741824.0 && c <= 1073741824.0 ? int(c) : (c > 0.0 ? 1073741824 : -1073741824);
}

// Builds `h` over `n` items whose boxes `box(i, lo, hi)` gives.
template <typename Box>
void buildHash(CellHash& h, std::size_t n, float cell, Box&& box) {
  h.cell = cell;
  uint32_t size = 1024;
  while (size < 2 * n) size *= 2;
  h.mask = size - 1;
  h.count.assign(size + 1, 0);
  h.large.clear();
  auto visit = [&](std::size_t i, auto&& f) {
    Vec3f lo, hi;
    if (!box(i, lo, hi)) return;
    int a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = cellOf(lo[k], cell);
      b[k] = cellOf(hi[k], cell);
      if (int64_t(b[k]) - a[k] >= kMaxCellsPerAxis) return;  // large: kept apart below
    }
    for (int x = a[0]; x <= b[0]; ++x)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int z = a[2]; z <= b[2]; ++z) f(h.slot(x, y, z));
  };
  for (std::size_t i = 0; i < n; ++i) visit(i, [&](uint32_t s) { ++h.count[s + 1]; });
  h.start.resize(size + 1);
  h.start[0] = 0;
  for (uint32_t s = 0; s < size; ++s) h.start[s + 1] = h.start[s] + h.count[s + 1];
  h.items.resize(h.start[size]);
  std::fill(h.count.begin(), h.count.end(), 0);
  for (std::size_t i = 0; i < n; ++i) visit(i, [&](uint32_t s) { h.items[h.start[s] + h.count[s]++] = uint32_t(i); });
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f lo, hi;
    if (!box(i, lo, hi)) continue;
    for (int k = 0; k < 3; ++k)
      if (int64_t(cellOf(hi[k], cell)) - cellOf(lo[k], cell) >= kMaxCellsPerAxis) {
        h.large.push_back(uint32_t(i));
        break;
      }
  }
}

template <std::size_t N>
bool boundsOf(const TetMesh& mesh, const std::array<uint32_t, N>& corners, Vec3f& lo, Vec3f& hi) {
  lo = hi = mesh.pos[corners[0]];
  for (uint32_t v : corners)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], mesh.pos[v][k]), hi[k] = std::max(hi[k], mesh.pos[v][k]);
  return true;
}

// How deep p is inside tet k: the smallest barycentric coordinate times
// the tet's size (negative outside).
double insideTet(const TetMesh& mesh, const Tet& k, const Vec3d& p) {
  for (int axis = 0; axis < 3; ++axis) {  // outside its box: outside it (most of a cell's tets)
    const float x = float(p[axis]);
    const float lo = std::min({mesh.pos[k[0]][axis], mesh.pos[k[1]][axis], mesh.pos[k[2]][axis], mesh.pos[k[3]][axis]});
    const float hi = std::max({mesh.pos[k[0]][axis], mesh.pos[k[1]][axis], mesh.pos[k[2]][axis], mesh.pos[k[3]][axis]});
    if (x < lo || x > hi) return -1.0;
  }
  const Vec3d a = mesh.pos[k[0]].cast<double>(), b = mesh.pos[k[1]].cast<double>();
  const Vec3d c = mesh.pos[k[2]].cast<double>(), d = mesh.pos[k[3]].cast<double>();
  const double volume = signedTetVolume(a, b, c, d);
  if (!(volume > 0.0)) return -1.0;  // inverted or flat: no inside to speak of
  const double w[4] = {signedTetVolume(p, b, c, d), signedTetVolume(a, p, c, d), signedTetVolume(a, b, p, d),
                       signedTetVolume(a, b, c, p)};
  const double least = std::min({w[0], w[1], w[2], w[3]}) / volume;
  return least > 0.0 ? least * std::cbrt(volume) : least;  // (the size only matters inside)
}

// The point of triangle abc nearest p, as barycentric weights (Ericson,
// Real-Time Collision Detection, 5.1.5, in our words: the region of the
// triangle's Voronoi diagram p falls in).
std::array<double, 3> nearestOnTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1, 0, 0};
  const Vec3d bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Vec3d cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double denom = 1.0 / (va + vb + vc);
  return {va * denom, vb * denom, vc * denom};
}

// The nearest surface triangle of piece `other` to p, searched in the cells
// within two of p's and among the large triangles; false when there is none.
bool nearestTriangle(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, const BoundarySurface& surface,
                     const CellHash& hash, uint32_t other, const Vec3d& p, PiecePair& pair) {
  double best = 1e300;
  auto consider = [&](uint32_t item) {
    const Tri& t = surface.triangles[item];
    if (vertexPiece[t[0]] != other) return;
    const Vec3d a = mesh.pos[t[0]].cast<double>(), b = mesh.pos[t[1]].cast<double>();
    const Vec3d c = mesh.pos[t[2]].cast<double>();
    const std::array<double, 3> w = nearestOnTriangle(p, a, b, c);
    const Vec3d q = a * w[0] + b * w[1] + c * w[2];
    const double d = dot(p - q, p - q);
    const Vec3d n = cross(b - a, c - a);
    if (d >= best || !(norm(n) > 0.0)) return;
    best = d;
    pair.triangle = t;
    pair.weight = {float(w[0]), float(w[1]), float(w[2])};
    pair.normal = (n / norm(n)).cast<float>();
  };
  const int cx = cellOf(float(p.x), hash.cell), cy = cellOf(float(p.y), hash.cell), cz = cellOf(float(p.z), hash.cell);
  for (int x = cx - 2; x <= cx + 2; ++x)
    for (int y = cy - 2; y <= cy + 2; ++y)
      for (int z = cz - 2; z <= cz + 2; ++z) {
        const uint32_t s = hash.slot(x, y, z);
        for (uint32_t i = hash.start[s]; i < hash.start[s + 1]; ++i) consider(hash.items[i]);
      }
  for (uint32_t item : hash.large) consider(item);
  return best < 1e300;
}

// Where vertex v's path this step, relative to the other pieces (its start
// moved by each triangle's own step), first enters another piece through
// one of its surface triangles: from in front of the triangle's plane to
// more than `tolerance` behind it, through the triangle. The triangles
// searched are those hashed (by their swept boxes) in the cells the
// vertex's own path covers grown by `reach` (the most another piece moved:
// a triangle that came to meet it), and the large ones. No cell more is
// needed: where the path meets a triangle's plane lies on the triangle as
// it ended, and within that grown box, so the candidates are the same in
// exact arithmetic (where two triangles are met at the same point, a
// shared edge or coplanar faces, the first visited wins, and the visit
// order is not that of a search with a cell more; the shipped scenes came
// out bit-identical). False when it enters none, or the box covers more
// than kMaxPathCells - 2 cells along an axis (not searched: the limit of
// the search with a cell more on each side).
constexpr int kMaxPathCells = 16;

bool entryTriangle(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, const BoundarySurface& surface,
                   const CellHash& hash, std::span<const Vec3f> start, uint32_t v, double tolerance, float reach,
                   PiecePair& pair) {
  const Vec3d e = mesh.pos[v].cast<double>();
  const uint32_t own = vertexPiece[v];
  double bestT = 2.0;
  auto consider = [&](uint32_t item) {
    const Tri& t = surface.triangles[item];
    if (vertexPiece[t[0]] == own) return;
    const Vec3d a = mesh.pos[t[0]].cast<double>(), b = mesh.pos[t[1]].cast<double>(), c = mesh.pos[t[2]].cast<double>();
    const Vec3d ab = b - a, ac = c - a, cr = cross(ab, ac);
    const double area = norm(cr);
    if (!(area > 0.0)) return;
    const Vec3d n = cr / area;
    const double to = dot(e - a, n);  // signed distances: + in front
    if (!(to < -tolerance)) return;   // (most triangles: tested before the path's start is made)
    Vec3d moved{};
    for (uint32_t k : t) moved += (mesh.pos[k] - start[k]).cast<double>();
    const Vec3d s0 = start[v].cast<double>() + moved / 3.0;
    const double from = dot(s0 - a, n);
    if (!(from >= 0.0)) return;
    const double t0 = from / (from - to);  // where along the path it meets the plane
    if (t0 >= bestT) return;
    const Vec3d q = s0 + (e - s0) * t0, aq = q - a;
    const double d00 = dot(ab, ab), d01 = dot(ab, ac), d11 = dot(ac, ac), d20 = dot(aq, ab), d21 = dot(aq, ac);
    const double den = d00 * d11 - d01 * d01;
    if (!(den > 0.0)) return;
    const double wb = (d11 * d20 - d01 * d21) / den, wc = (d00 * d21 - d01 * d20) / den;
    if (wb < 0.0 || wc < 0.0 || wb + wc > 1.0) return;
    bestT = t0;
    pair.triangle = t;
    pair.weight = {float(1.0 - wb - wc), float(wb), float(wc)};
    pair.normal = n.cast<float>();
  };
  int a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = cellOf(std::min(start[v][k], mesh.pos[v][k]) - reach, hash.cell);
    b[k] = cellOf(std::max(start[v][k], mesh.pos[v][k]) + reach, hash.cell);
    if (int64_t(b[k]) - a[k] > kMaxPathCells - 2) return false;  // (the limit as when a cell more was searched)
  }
  for (int x = a[0]; x <= b[0]; ++x)
    for (int y = a[1]; y <= b[1]; ++y)
      for (int z = a[2]; z <= b[2]; ++z) {
        const uint32_t sl = hash.slot(x, y, z);
        for (uint32_t i = hash.start[sl]; i < hash.start[sl + 1]; ++i) consider(hash.items[i]);
      }
  for (uint32_t item : hash.large) consider(item);
  return bestT <= 1.0;
}

}  // namespace

uint32_t CellHash::slot(int x, int y, int z) const {
  const uint32_t h = (uint32_t(x) * 73856093u) ^ (uint32_t(y) * 19349663u) ^ (uint32_t(z) * 83492791u);
  return h & mask;
}

std::span<const uint32_t> CellHash::at(const Vec3f& p) const {
  const uint32_t s = slot(cellOf(p.x, cell), cellOf(p.y, cell), cellOf(p.z, cell));
  return {items.data() + start[s], items.data() + start[s + 1]};
}

// Per piece, the union of where its box overlaps the other pieces' boxes
// (empty: lo > hi): only there can it touch one (the broadphase of pieces).
// With `start`, the boxes hold where the vertices began the step too (swept
// boxes: a piece that went through another in one step still meets it).
void overlapBoxes(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieces,
                  std::span<const Vec3f> start, PieceContactScratch& s) {
  const float inf = 1e30f;
  s.lo.assign(pieces, Vec3f{inf, inf, inf});
  s.hi.assign(pieces, Vec3f{-inf, -inf, -inf});
  s.moved.assign(pieces, 0.0f);
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (!mesh.vertexValid[v] || p >= pieces) continue;
    for (int k = 0; k < 3; ++k) s.lo[p][k] = std::min(s.lo[p][k], mesh.pos[v][k]), s.hi[p][k] = std::max(s.hi[p][k], mesh.pos[v][k]);
    if (start.empty()) continue;
    for (int k = 0; k < 3; ++k) s.lo[p][k] = std::min(s.lo[p][k], start[v][k]), s.hi[p][k] = std::max(s.hi[p][k], start[v][k]);
    s.moved[p] = std::max(s.moved[p], norm(mesh.pos[v] - start[v]));
  }
  // The two pieces that moved most (what another piece may have moved
  // towards a vertex, at most: the most any other piece moved).
  s.mostMoved = kInvalidIndex;
  s.mostMove = s.nextMove = 0.0f;
  for (uint32_t p = 0; p < pieces && !start.empty(); ++p) {
    if (s.moved[p] > s.mostMove) {
      s.nextMove = s.mostMove;
      s.mostMove = s.moved[p];
      s.mostMoved = p;
    } else {
      s.nextMove = std::max(s.nextMove, s.moved[p]);
    }
  }
  s.overlapLo.assign(pieces, Vec3f{inf, inf, inf});
  s.overlapHi.assign(pieces, Vec3f{-inf, -inf, -inf});
  // Sort and sweep along x: only pieces whose x ranges overlap are compared.
  s.order.resize(pieces);
  for (uint32_t p = 0; p < pieces; ++p) s.order[p] = p;
  std::sort(s.order.begin(), s.order.end(), [&](uint32_t a, uint32_t b) {
    return s.lo[a].x != s.lo[b].x ? s.lo[a].x < s.lo[b].x : a < b;
  });
  for (uint32_t i = 0; i < pieces; ++i)
    for (uint32_t j = i + 1; j < pieces && s.lo[s.order[j]].x <= s.hi[s.order[i]].x; ++j) {
      const uint32_t a = s.order[i], b = s.order[j];
      Vec3f lo, hi;
      bool meet = true;
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::max(s.lo[a][k], s.lo[b][k]);
        hi[k] = std::min(s.hi[a][k], s.hi[b][k]);
        meet = meet && lo[k] <= hi[k];
      }
      if (!meet) continue;
      for (uint32_t p : {a, b})
        for (int k = 0; k < 3; ++k)
          s.overlapLo[p][k] = std::min(s.overlapLo[p][k], lo[k]), s.overlapHi[p][k] = std::max(s.overlapHi[p][k], hi[k]);
    }
}

bool inOverlap(const PieceContactScratch& s, uint32_t p, const Vec3f& lo, const Vec3f& hi) {
  for (int k = 0; k < 3; ++k)
    if (hi[k] < s.overlapLo[p][k] || lo[k] > s.overlapHi[p][k]) return false;
  return true;
}

namespace {

// Whether a pair found inside, but within the tolerance, is the resting
// contact of the last step: the same vertex and triangle, which moved
// less than resting.move against each other in the step.
bool stillResting(const TetMesh& mesh, std::span<const Vec3f> start, const RestingPairs& resting,
                  const PiecePair& pair) {
  if (start.empty() || pair.vertex >= resting.triangle.size() || resting.triangle[pair.vertex] != pair.triangle)
    return false;
  Vec3f moved = mesh.pos[pair.vertex] - start[pair.vertex];
  for (int i = 0; i < 3; ++i) moved -= (mesh.pos[pair.triangle[i]] - start[pair.triangle[i]]) * pair.weight[i];
  return norm(moved) < resting.move;
}

}  // namespace

void findPiecePairs(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieces,
                    const BoundarySurface& surface, float cell, float tolerance, PieceContactScratch& s,
                    std::span<const Vec3f> start, const RestingPairs& resting) {
  s.pairs.clear();
  overlapBoxes(mesh, vertexPiece, pieces, start, s);
  bool any = false;
  for (uint32_t p = 0; p < pieces; ++p) any = any || s.overlapLo[p].x <= s.overlapHi[p].x;
  if (!any) return;
  buildHash(s.tets, mesh.tetCount(), cell, [&](std::size_t t, Vec3f& lo, Vec3f& hi) {
    return mesh.tetValid[t] && boundsOf(mesh, mesh.tets[t], lo, hi) && vertexPiece[mesh.tets[t][0]] < pieces &&
           inOverlap(s, vertexPiece[mesh.tets[t][0]], lo, hi);
  });
  // Triangles by their swept boxes (where they began the step too, with
  // `start`): a face that came to meet a vertex is where that vertex's
  // path, relative to it, is looked for.
  buildHash(s.triangles, surface.triangles.size(), cell, [&](std::size_t i, Vec3f& lo, Vec3f& hi) {
    const uint32_t p = vertexPiece[surface.triangles[i][0]];
    boundsOf(mesh, surface.triangles[i], lo, hi);
    if (!start.empty())
      for (uint32_t v : surface.triangles[i])
        for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], start[v][k]), hi[k] = std::max(hi[k], start[v][k]);
    return p < pieces && inOverlap(s, p, lo, hi);
  });
  s.onSurface.assign(mesh.vertexCount(), 0);
  for (const Tri& t : surface.triangles)
    for (uint32_t v : t) s.onSurface[v] = 1;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    if (!s.onSurface[v] || !mesh.vertexValid[v] || vertexPiece[v] >= pieces) continue;
    Vec3f lo = mesh.pos[v], hi = mesh.pos[v];
    // The path relative to the others is followed when it can be longer
    // than the tolerance: this vertex moved, or another piece did.
    const float reach = start.empty() ? 0.0f : vertexPiece[v] == s.mostMoved ? s.nextMove : s.mostMove;
    const bool path = !start.empty() && norm(mesh.pos[v] - start[v]) + reach > tolerance;
    if (path)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], start[v][k]), hi[k] = std::max(hi[k], start[v][k]);
    if (!inOverlap(s, vertexPiece[v], lo, hi)) continue;
    const Vec3d p = mesh.pos[v].cast<double>();
    PiecePair pair;
    pair.vertex = v;
    // A vertex that moved more than the tolerance is put back through the
    // face it entered by (a fast ball through a thin plate ends past its
    // far face, or nearer to it than to the one it came through).
    bool found = path && entryTriangle(mesh, vertexPiece, surface, s.triangles, start, v, tolerance, reach, pair);
    if (!found) {
      uint32_t other = kInvalidIndex;
      double depth = 0.0;
      auto consider = [&](uint32_t t) {
        const Tet& k = mesh.tets[t];
        if (!mesh.tetValid[t] || vertexPiece[k[0]] == vertexPiece[v]) return;
        const double inside = insideTet(mesh, k, p);
        if (inside > depth) {
          depth = inside;
          other = vertexPiece[k[0]];
        }
      };
      for (uint32_t t : s.tets.at(mesh.pos[v])) consider(t);
      for (uint32_t t : s.tets.large) consider(t);
      if (other == kInvalidIndex) continue;
      // How deep is measured to the other piece's surface (inside one of its
      // tets, a vertex can be near an inner face and far from the surface).
      found = nearestTriangle(mesh, vertexPiece, surface, s.triangles, other, p, pair);
    }
    if (!found) continue;
    const Vec3d n = pair.normal.cast<double>();
    Vec3d q{};
    for (int i = 0; i < 3; ++i) q += mesh.pos[pair.triangle[i]].cast<double>() * double(pair.weight[i]);
    pair.depth = float(-dot(p - q, n));
    if (pair.depth > tolerance || (pair.depth > 0.0f && stillResting(mesh, start, resting, pair)))
      s.pairs.push_back(pair);
  }
}

}  // namespace csmfrac
