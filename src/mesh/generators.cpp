// Meshes made in code, shared by the tests, benchmarks and scenes: a single
// regular tet (the smallest mesh with a well-known answer for every
// quantity), a structured grid box that needs no TetGen and whose counts are
// known exactly, and a TetGen-meshed box for realistic, unstructured input.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/generators.hpp"
#include "mesh/tetgen_bridge.hpp"

namespace csmfrac {
namespace {

// 2^26 tets: ~1 GB of tets, far inside the 32-bit vertex and tet indices.
// The scene reader (mesh.cells) checks the same limit.
constexpr std::uint64_t kMaxGridTets = std::uint64_t{1} << 26;

void requirePositiveSize(const Vec3d& size, const char* generator) {
  if (!isFinite(size) || size.x <= 0.0 || size.y <= 0.0 || size.z <= 0.0) {
    throw Error(ErrorKind::Usage, std::string(generator) + ": box size must be finite and positive on every axis");
  }
}

std::string formatVec(const Vec3d& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%g, %g, %g)", v.x, v.y, v.z);
  return text;
}

// Sign of the determinant of three integer corner offsets of a unit cell.
int orientation(const std::array<int, 3>& a, const std::array<int, 3>& b, const std::array<int, 3>& c) {
  const int det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                  a[2] * (b[0] * c[1] - b[1] * c[0]);
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

// The six tets of a unit cell that all share its main diagonal (0,0,0)-(1,1,1):
// one per order in which a path along the cell edges can step through the
// three axes (Kuhn's subdivision). Every cell uses the same diagonal
// direction, so the face diagonals of neighbouring cells coincide and the
// mesh is conforming. Corners are offsets (0 or 1 per axis) in the cell.
using CellTet = std::array<std::array<int, 3>, 4>;
std::array<CellTet, 6> kuhnCellTets() {
  static constexpr std::array<std::array<int, 3>, 6> kAxisOrders = {{
      {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  std::array<CellTet, 6> tets{};
  for (std::size_t t = 0; t < kAxisOrders.size(); ++t) {
    const auto& order = kAxisOrders[t];
    std::array<int, 3> first{}, second{};
    first[order[0]] = 1;
    second = first;
    second[order[1]] = 1;
    CellTet tet = {{{0, 0, 0}, first, second, {1, 1, 1}}};
    // Odd axis orders give left-handed tets; swapping two corners fixes them.
    if (orientation(tet[1], tet[2], tet[3]) < 0) std::swap(tet[1], tet[2]);
    tets[t] = tet;
  }
  return tets;
}

}  // namespace

RawTetMesh makeSingleTet(double edgeLength) {
  if (!std::isfinite(edgeLength) || edgeLength <= 0.0) {
    throw Error(ErrorKind::Usage, "makeSingleTet: edge length must be finite and positive");
  }
  // Base: equilateral triangle on y = 0 centred on the y axis; apex above
  // its centre at the height that makes all six edges equal.
  const double radius = edgeLength / std::sqrt(3.0);
  const double halfSide = 0.5 * edgeLength;
  const double height = edgeLength * std::sqrt(2.0 / 3.0);
  RawTetMesh raw;
  // The base is listed clockwise seen from the apex, which is what makes
  // (0, 1, 2, 3) positive in the kTetFaces convention.
  raw.points = {{radius, 0.0, 0.0}, {-0.5 * radius, 0.0, -halfSide}, {-0.5 * radius, 0.0, halfSide}, {0.0, height, 0.0}};
  raw.tets = {{0, 1, 2, 3}};
  raw.tetLine = {0};
  raw.source = "makeSingleTet(" + std::to_string(edgeLength) + ")";
  return raw;
}

RawTetMesh makeGridBox(const Vec3d& origin, const Vec3d& size, int nx, int ny, int nz) {
  requirePositiveSize(size, "makeGridBox");
  if (!isFinite(origin)) throw Error(ErrorKind::Usage, "makeGridBox: origin must be finite");
  if (nx < 1 || ny < 1 || nz < 1) throw Error(ErrorKind::Usage, "makeGridBox: cell counts must be at least 1");
  // In double: exact up to 2^53, and 6 * INT_MAX^3 cannot overflow it.
  const double tetCount = 6.0 * double(nx) * double(ny) * double(nz);
  if (tetCount > double(kMaxGridTets)) {
    char count[64];
    std::snprintf(count, sizeof count, "%.0f", tetCount);
    throw Error(ErrorKind::Usage, "makeGridBox: " + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                                      std::to_string(nz) + " cells give " + count +
                                      " tetrahedra (6 per cell), more than the limit of " +
                                      std::to_string(kMaxGridTets));
  }
  const auto px = static_cast<std::size_t>(nx) + 1;
  const auto py = static_cast<std::size_t>(ny) + 1;
  const auto pz = static_cast<std::size_t>(nz) + 1;
  if (px * py * pz > UINT32_MAX) throw Error(ErrorKind::Usage, "makeGridBox: too many vertices");

  RawTetMesh raw;
  raw.source = "makeGridBox(" + std::to_string(nx) + "x" + std::to_string(ny) + "x" + std::to_string(nz) + ")";
  const auto vertexId = [&](std::size_t i, std::size_t j, std::size_t k) {
    return static_cast<uint32_t>(i + px * (j + py * k));
  };
  raw.points.reserve(px * py * pz);
  for (std::size_t k = 0; k < pz; ++k) {
    for (std::size_t j = 0; j < py; ++j) {
      for (std::size_t i = 0; i < px; ++i) {
        // Computed from the index (not accumulated) so that the far faces lie
        // exactly at origin + size.
        raw.points.push_back({origin.x + size.x * (double(i) / nx), origin.y + size.y * (double(j) / ny),
                              origin.z + size.z * (double(k) / nz)});
      }
    }
  }
  const std::array<CellTet, 6> cellTets = kuhnCellTets();
  raw.tets.reserve(6 * static_cast<std::size_t>(nx) * ny * nz);
  for (std::size_t k = 0; k + 1 < pz; ++k) {
    for (std::size_t j = 0; j + 1 < py; ++j) {
      for (std::size_t i = 0; i + 1 < px; ++i) {
        for (const CellTet& cellTet : cellTets) {
          Tet tet{};
          for (std::size_t c = 0; c < 4; ++c) {
            tet[c] = vertexId(i + cellTet[c][0], j + cellTet[c][1], k + cellTet[c][2]);
          }
          raw.tets.push_back(tet);
        }
      }
    }
  }
  raw.tetLine.assign(raw.tets.size(), 0);
  return raw;
}

RawTetMesh makeTetGenBox(const Vec3d& origin, const Vec3d& size, const std::string& switches,
                         const TetGenLimits& limits) {
  requirePositiveSize(size, "makeTetGenBox");
  if (!isFinite(origin)) throw Error(ErrorKind::Usage, "makeTetGenBox: origin must be finite");
  // Corner c has offset bit 0 -> x, bit 1 -> y, bit 2 -> z.
  std::vector<Vec3d> corners;
  for (int c = 0; c < 8; ++c) {
    corners.push_back({origin.x + ((c & 1) ? size.x : 0.0), origin.y + ((c & 2) ? size.y : 0.0),
                       origin.z + ((c & 4) ? size.z : 0.0)});
  }
  // One quad per box face, each listed as a ring of its corners.
  const std::vector<std::vector<uint32_t>> faces = {
      {0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 5, 7, 6}};
  const std::string source = "makeTetGenBox(" + formatVec(origin) + ", " + formatVec(size) + ", \"" + switches + "\")";
  return tetrahedralizePolygons(corners, faces, switches, source, limits);
}

}  // namespace csmfrac
