// Surface OBJ output. Vertices are written once (only those the surface
// uses, in ascending id order), then the shading normals (smooth within the
// renderer's crease angle, flat on cracks: mesh/surface_normals.hpp), each
// distinct one once; faces are grouped by piece and, inside a piece, by
// origin, so viewers can colour crack faces apart from the skin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_map>

#include "csmfrac/export.hpp"
#include "mesh/surface_normals.hpp"

namespace csmfrac {

std::string surfaceObjText(const BoundarySurface& surface, std::span<const Vec3f> positions,
                           const std::string& mtllib, const std::string& comment, bool normals) {
  std::vector<uint32_t> objIndex(positions.size(), kInvalidIndex);
  for (const Tri& tri : surface.triangles)
    for (uint32_t v : tri) objIndex[v] = 0;

  std::string out;
  out.reserve(surface.triangles.size() * 80 + 256);
  if (!comment.empty()) out += "# " + comment + "\n";
  if (!mtllib.empty()) out += "mtllib " + mtllib + "\n";
  char buf[128];
  uint32_t next = 1;
  for (std::size_t v = 0; v < positions.size(); ++v) {
    if (objIndex[v] == kInvalidIndex) continue;
    objIndex[v] = next++;
    std::snprintf(buf, sizeof buf, "v %.7g %.7g %.7g\n", positions[v].x, positions[v].y, positions[v].z);
    out += buf;
  }

  // Normals to three decimals (a twentieth of a degree), each written once:
  // the corners of a flat face, and of a crack's facets in one plane, share one.
  std::vector<uint32_t> cornerNormal;  // 3 per triangle: the vn number
  if (normals) {
    NormalScratch scratch;
    std::vector<Vec3f> unit;
    cornerNormals(positions, surface, kDefaultCreaseDegrees, true, scratch, unit);
    std::unordered_map<std::string, uint32_t> written;
    cornerNormal.resize(unit.size());
    for (std::size_t k = 0; k < unit.size(); ++k) {
      // Rounded first, and -0 made 0, so that equal directions print alike.
      auto r = [](float x) { return std::round(double(x) * 1000.0) / 1000.0 + 0.0; };
      const Vec3f& n = unit[k];
      const int length = std::snprintf(buf, sizeof buf, "vn %.3f %.3f %.3f\n", r(n.x), r(n.y), r(n.z));
      const auto [it, added] = written.emplace(std::string(buf, std::size_t(length)), uint32_t(written.size() + 1));
      if (added) out += it->first;
      cornerNormal[k] = it->second;
    }
  }

  // Order: piece, then tag (surface before fracture), then original order.
  std::vector<uint32_t> order(surface.triangles.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    if (surface.piece[a] != surface.piece[b]) return surface.piece[a] < surface.piece[b];
    return surface.tags[a] < surface.tags[b];
  });
  uint32_t piece = kInvalidIndex;
  int tag = -1;
  for (uint32_t i : order) {
    if (surface.piece[i] != piece) {
      piece = surface.piece[i];
      tag = -1;
      std::snprintf(buf, sizeof buf, "o piece_%u\n", piece);
      out += buf;
    }
    if (int(surface.tags[i]) != tag) {
      tag = int(surface.tags[i]);
      out += surface.tags[i] == FaceTag::Crack ? "usemtl fracture\n" : "usemtl surface\n";
    }
    const Tri& t = surface.triangles[i];
    if (normals) {
      const uint32_t* n = &cornerNormal[3 * std::size_t(i)];
      std::snprintf(buf, sizeof buf, "f %u//%u %u//%u %u//%u\n", objIndex[t[0]], n[0], objIndex[t[1]], n[1],
                    objIndex[t[2]], n[2]);
    } else {
      std::snprintf(buf, sizeof buf, "f %u %u %u\n", objIndex[t[0]], objIndex[t[1]], objIndex[t[2]]);
    }
    out += buf;
  }
  return out;
}

std::string surfaceMtlText() {
  return "# csmfrac materials: original surface and crack faces\n"
         "newmtl surface\nKd 0.70 0.72 0.78\nKa 0.1 0.1 0.1\n\n"
         "newmtl fracture\nKd 0.85 0.35 0.20\nKa 0.1 0.1 0.1\n";
}

}  // namespace csmfrac
