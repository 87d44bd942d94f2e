// Surface OBJ output. Vertices are written once (only those the surface
// uses, in ascending id order), then the shading normals (smooth within the
// renderer's crease angle, flat on cracks: mesh/surface_normals.hpp) and
// the texture coordinates where there are any, each distinct one once; faces are grouped by piece and, inside a piece, by
// origin, so viewers can colour crack faces apart from the skin.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <unordered_map>

#include "csmfrac/export.hpp"
#include "mesh/surface_normals.hpp"

namespace csmfrac {

namespace {

// The corners' values rounded to `decimals` places, as integers: equal
// keys print alike, so each distinct line is written once (without building
// a string per corner). Values are clamped to +-1e12 first, so that any
// float has a key (NaN that of 0).
using RoundedKey = std::array<int64_t, 3>;
struct RoundedKeyHash {
  std::size_t operator()(const RoundedKey& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int64_t w : k) h = (h ^ uint64_t(w)) * 1099511628211ull;
    return std::size_t(h);
  }
};
int64_t rounded(float x, double scale) {
  return std::isnan(x) ? 0 : std::llround(std::clamp(double(x), -1e12, 1e12) * scale);
}

// Writes `prefix` and the first `dims` values of each distinct key (one per
// corner) once, to `decimals` places; returns each corner's line number
// (1-based, OBJ's numbering).
std::vector<uint32_t> writeOnce(const std::vector<RoundedKey>& keys, const char* prefix, int dims, int decimals,
                                std::string& out) {
  const double scale = std::pow(10.0, decimals);
  std::unordered_map<RoundedKey, uint32_t, RoundedKeyHash> written;
  written.reserve(keys.size() / 2);
  std::vector<uint32_t> number(keys.size());
  char buf[128];
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const auto [it, added] = written.emplace(keys[k], uint32_t(written.size() + 1));
    if (added) {
      out += prefix;
      for (int d = 0; d < dims; ++d) {
        // + 0.0 makes -0 print as 0.
        std::snprintf(buf, sizeof buf, " %.*f", decimals, double(keys[k][std::size_t(d)]) / scale + 0.0);
        out += buf;
      }
      out += '\n';
    }
    number[k] = it->second;
  }
  return number;
}

}  // namespace

std::string surfaceObjText(const BoundarySurface& surface, std::span<const Vec3f> positions,
                           const std::string& mtllib, const std::string& comment, bool normals,
                           std::span<const TexCoord> uv) {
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
    std::vector<RoundedKey> keys(unit.size());
    for (std::size_t k = 0; k < unit.size(); ++k)
      keys[k] = {rounded(unit[k].x, 1e3), rounded(unit[k].y, 1e3), rounded(unit[k].z, 1e3)};
    cornerNormal = writeOnce(keys, "vn", 3, 3, out);
  }
  // Texture coordinates to six decimals (a millionth of the texture).
  const bool withUv = !uv.empty();
  std::vector<uint32_t> cornerUv;  // 3 per triangle: the vt number
  if (withUv) {
    std::vector<RoundedKey> keys(uv.size());
    for (std::size_t k = 0; k < uv.size(); ++k) keys[k] = {rounded(uv[k][0], 1e6), rounded(uv[k][1], 1e6), 0};
    cornerUv = writeOnce(keys, "vt", 2, 6, out);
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
    out += 'f';
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t k = 3 * std::size_t(i) + c;
      if (withUv && normals) std::snprintf(buf, sizeof buf, " %u/%u/%u", objIndex[t[c]], cornerUv[k], cornerNormal[k]);
      else if (withUv) std::snprintf(buf, sizeof buf, " %u/%u", objIndex[t[c]], cornerUv[k]);
      else if (normals) std::snprintf(buf, sizeof buf, " %u//%u", objIndex[t[c]], cornerNormal[k]);
      else std::snprintf(buf, sizeof buf, " %u", objIndex[t[c]]);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

std::string surfaceMtlText() {
  return "# csmfrac materials: original surface and crack faces\n"
         "newmtl surface\nKd 0.70 0.72 0.78\nKa 0.1 0.1 0.1\n\n"
         "newmtl fracture\nKd 0.85 0.35 0.20\nKa 0.1 0.1 0.1\n";
}

}  // namespace csmfrac
