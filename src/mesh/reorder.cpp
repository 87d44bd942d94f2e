// Space-filling-curve order for a loaded mesh: vertices sorted along a
// Morton (Z-order) curve through their bounding box, tets sorted by their
// smallest new vertex id. Clusters are made per vertex in vertex order, so
// neighbouring clusters then sit next to each other in memory and a sweep
// walks the positions array almost in order.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {
namespace {

// The bits of a 21-bit integer spread to every third bit of 63.
uint64_t spread3(uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

}  // namespace

std::vector<uint32_t> reorderMorton(RawTetMesh& mesh) {
  const std::size_t n = mesh.points.size();
  // A mesh buildTetMesh would refuse stays as it is, so that its error names
  // the vertex or tet of the source.
  for (const Vec3d& p : mesh.points)
    if (!isFinite(p)) return {};
  for (const Tet& t : mesh.tets)
    for (uint32_t v : t)
      if (v >= n) return {};
  if (n == 0) return {};
  std::vector<uint32_t> newId(n);
  Vec3d lo = mesh.points[0], hi = mesh.points[0];
  for (const Vec3d& p : mesh.points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  // One scale for every axis, so the curve's cells are cubes. An extent
  // that is zero, denormal or overflows leaves the order as it is.
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  if (!(extent > 0.0) || !std::isfinite(extent) || !std::isnormal(extent)) return {};
  auto cell = [&](double x, double low) {
    return uint64_t(std::clamp((x - low) / extent, 0.0, 1.0) * double((1 << 21) - 1));
  };
  std::vector<uint64_t> code(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3d& p = mesh.points[v];
    code[v] = spread3(cell(p.x, lo.x)) | spread3(cell(p.y, lo.y)) << 1 | spread3(cell(p.z, lo.z)) << 2;
  }
  std::vector<uint32_t> order(n);  // new id -> old id
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return code[a] < code[b]; });
  std::vector<Vec3d> points(n);
  for (uint32_t k = 0; k < n; ++k) {
    newId[order[k]] = k;
    points[k] = mesh.points[order[k]];
  }
  mesh.points = std::move(points);

  // Tets: renumbered corners (the corner order, and so the orientation, is
  // kept), then sorted by their smallest corner; tetLine follows its tet.
  const std::size_t nt = mesh.tets.size();
  std::vector<uint32_t> tetOrder(nt), low(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (uint32_t& v : mesh.tets[t]) v = newId[v];
    low[t] = *std::min_element(mesh.tets[t].begin(), mesh.tets[t].end());
  }
  std::iota(tetOrder.begin(), tetOrder.end(), 0u);
  std::stable_sort(tetOrder.begin(), tetOrder.end(), [&](uint32_t a, uint32_t b) { return low[a] < low[b]; });
  std::vector<Tet> tets(nt);
  std::vector<std::size_t> lines(mesh.tetLine.size() == nt ? nt : 0);
  for (std::size_t k = 0; k < nt; ++k) {
    tets[k] = mesh.tets[tetOrder[k]];
    if (!lines.empty()) lines[k] = mesh.tetLine[tetOrder[k]];
  }
  mesh.tets = std::move(tets);
  if (!lines.empty()) mesh.tetLine = std::move(lines);
  return newId;
}

}  // namespace csmfrac
