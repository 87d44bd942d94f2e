// The section of a piece by a plane, and the weakest one near a starting
// crack (weakest_section.hpp). Why: the cluster that first passes the
// threshold is the one whose fit reads the largest stretch, and beside a
// notch's root that is often a cluster on the notch's flank (a V groove's
// flank reads 1.32 where its root reads 1.23, measured on
// grooved_cylinder). A crack through that cluster's centroid crosses the
// bar where the flank widens it, not at the root the load is funnelled
// through. The load per area is largest where the section is smallest, so
// the crack goes there, within the cluster's reach.
#include "fracture/weakest_section.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace csmfrac {

namespace {

// Whether the tet lies across the plane (a vertex strictly on each side)
// or has a face in it (three vertices on it): the tets a section is made of.
bool inSection(const std::array<double, 4>& d) {
  int above = 0, below = 0, on = 0;
  for (double x : d) {
    above += x > 0.0;
    below += x < 0.0;
    on += x == 0.0;
  }
  return (above > 0 && below > 0) || on == 3;
}

// The area of the plane's section of one tet: the polygon through the
// vertices on the plane and the points where its edges cross it (three or
// four corners), or half a face that lies in it.
double tetSectionArea(const std::array<Vec3d, 4>& x, const std::array<double, 4>& d, const Vec3d& normal,
                      bool faceShared) {
  std::array<Vec3d, 4> corner;
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (d[i] == 0.0) corner[n++] = x[i];
  const bool face = n == 3;
  if (face && !faceShared) return 0.0;  // the piece's surface or a crack: nothing joined across it
  for (int i = 0; i < 4 && !face; ++i)
    for (int j = i + 1; j < 4; ++j)
      if ((d[i] > 0.0 && d[j] < 0.0) || (d[i] < 0.0 && d[j] > 0.0)) corner[n++] = x[i] + (x[j] - x[i]) * (d[i] / (d[i] - d[j]));
  if (n < 3) return 0.0;
  // Order the corners round their centre (the polygon is convex), then fan.
  Vec3d centre{};
  for (int i = 0; i < n; ++i) centre += corner[i];
  centre = centre / double(n);
  const Vec3d u = normalized(std::abs(normal.x) < 0.9 ? cross(normal, Vec3d{1, 0, 0}) : cross(normal, Vec3d{0, 1, 0}));
  const Vec3d v = cross(normal, u);
  std::array<double, 4> angle{};
  for (int i = 0; i < n; ++i) angle[i] = std::atan2(dot(corner[i] - centre, v), dot(corner[i] - centre, u));
  std::array<int, 4> order{0, 1, 2, 3};
  std::sort(order.begin(), order.begin() + n, [&](int a, int b) { return angle[a] < angle[b]; });
  double area = 0.0;
  for (int i = 1; i + 1 < n; ++i)
    area += 0.5 * std::abs(dot(cross(corner[order[i]] - corner[order[0]], corner[order[i + 1]] - corner[order[0]]), normal));
  return face ? 0.5 * area : area;
}

// Whether a tet other than t has the face of t's vertices that lie in the
// plane (d == 0): the material goes on across it. A surface face, or a crack
// face (its vertices copied apart), has no such tet; a crack face whose
// vertices were not copied (a slit's rim) has one, and its tag says so.
bool faceJoined(const TetMesh& mesh, const Csr& vertexTets, uint32_t t, const std::array<double, 4>& d) {
  std::array<uint32_t, 3> face{};
  int n = 0, off = -1;
  for (int i = 0; i < 4; ++i)
    if (d[i] == 0.0 && n < 3)
      face[n++] = mesh.tets[t][i];
    else
      off = i;
  if (n != 3 || off < 0) return false;
  if (t < mesh.faceTag.size() && mesh.faceTag[t][off] == FaceTag::Crack) return false;
  for (const uint32_t* it = vertexTets.begin(face[0]); it != vertexTets.end(face[0]); ++it) {
    if (*it == t) continue;
    const Tet& o = mesh.tets[*it];
    if (std::find(o.begin(), o.end(), face[1]) != o.end() && std::find(o.begin(), o.end(), face[2]) != o.end()) return true;
  }
  return false;
}

}  // namespace

double sectionArea(const TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> seeds, const CutPlane& plane,
                   std::vector<uint8_t>& mark) {
  if (mark.size() < mesh.tetCount()) mark.resize(mesh.tetCount(), 0);
  std::vector<uint32_t> section, marked;
  auto visit = [&](uint32_t t) {
    if (mark[t] || !mesh.tetValid[t]) return;
    mark[t] = 1;
    marked.push_back(t);
    std::array<double, 4> d;
    for (int i = 0; i < 4; ++i) d[i] = plane.distance(mesh.restPos[mesh.tets[t][i]].cast<double>());
    if (inSection(d)) section.push_back(t);
  };
  for (uint32_t t : seeds)
    if (t < mesh.tetCount()) visit(t);
  if (section.empty()) {
    for (uint32_t t : marked) mark[t] = 0;
    return std::numeric_limits<double>::infinity();
  }
  double area = 0.0;
  for (std::size_t i = 0; i < section.size(); ++i) {
    const Tet& tet = mesh.tets[section[i]];
    std::array<Vec3d, 4> x;
    std::array<double, 4> d;
    for (int k = 0; k < 4; ++k) {
      x[k] = mesh.restPos[tet[k]].cast<double>();
      d[k] = plane.distance(x[k]);
    }
    area += tetSectionArea(x, d, plane.normal, faceJoined(mesh, vertexTets, section[i], d));
    // Grow through the vertices of the section's tets (not its faces: a
    // tet that meets the plane in an edge of the section still joins).
    for (uint32_t v : tet)
      for (const uint32_t* it = vertexTets.begin(v); it != vertexTets.end(v); ++it) visit(*it);
  }
  for (uint32_t t : marked) mark[t] = 0;
  // Only surface in the plane (an end face): nothing crosses it.
  return area > 0.0 ? area : std::numeric_limits<double>::infinity();
}

CutPlane weakestSection(const TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> seeds,
                        const CutPlane& plane, double reach, int steps) {
  steps = std::max(steps, 1);
  // Tries at k reach / steps for |k| <= steps, and one more on each side,
  // past reach, that only shows whether the section widens again there.
  const int outer = steps + 1;
  auto moved = [&](int k) {
    return CutPlane{plane.point + plane.normal * (reach * double(k) / double(steps)), plane.normal};
  };
  std::vector<uint8_t> mark;
  std::vector<double> area;  // at k + outer
  for (int k = -outer; k <= outer; ++k) area.push_back(sectionArea(mesh, vertexTets, seeds, moved(k), mark));
  auto at = [&](int k) { return area[std::size_t(k + outer)]; };
  const double unmoved = at(0);
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = -steps; k <= steps; ++k) smallest = std::min(smallest, at(k));
  const double tie = smallest * (1.0 + kSectionTie), smaller = unmoved * (1.0 - kSectionTie);
  if (!std::isfinite(smallest) || !(smallest < smaller)) return plane;
  // The moves to the smallest sections that are themselves smaller than
  // the unmoved one: nearest first, then the smaller section, then the
  // side against the normal (a fixed order; the normal's sign is the
  // eigenvector's).
  std::vector<int> candidates;
  for (int k = -steps; k <= steps; ++k)
    if (at(k) <= tie && at(k) < smaller) candidates.push_back(k);
  std::sort(candidates.begin(), candidates.end(), [&](int a, int b) {
    if (std::abs(a) != std::abs(b)) return std::abs(a) < std::abs(b);
    return at(a) != at(b) ? at(a) < at(b) : a < b;
  });
  // The first in a neck: beyond the run of smallest sections round it, a
  // wider one on both sides. A body's sections also shrink towards its
  // ends and corners (a bar's end face met by a tilted plane, a sphere's
  // poles, a cube's corner), and a plane moved there would clip the end
  // instead of crossing what carries the load.
  for (int k : candidates) {
    int lo = k, hi = k;
    while (lo > -outer && at(lo - 1) <= tie) --lo;
    while (hi < outer && at(hi + 1) <= tie) ++hi;
    if (lo > -outer && hi < outer && std::isfinite(at(lo - 1)) && std::isfinite(at(hi + 1))) return moved(k);
  }
  return plane;
}

}  // namespace csmfrac
