// The tetrahedral mesh the simulation runs on, and the free functions that
// derive things from it (volumes, masses, adjacency, boundary surface, pieces).
//
// Layout: structure of arrays. Vertex and tet arrays only grow; removed
// elements are flagged invalid (thesis §5.4, "invalidate, don't delete"), so
// every index stays stable until an explicit compaction.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "csmfrac/vec3.hpp"

namespace csmfrac {

using Tet = std::array<uint32_t, 4>;
using Tri = std::array<uint32_t, 3>;

// Where a face came from, so crack faces can be told from the original skin.
enum class FaceTag : uint8_t { Surface = 0, Crack = 1 };

// Outward faces of a positively oriented tet (a, b, c, d): face i is opposite
// vertex i and its winding gives an outward normal by the right-hand rule.
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces = {{
    {1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

// A mesh as read from a file or made by a generator, before validation.
// tetLine[i] is the source line of tet i (0 when not from a text file).
struct RawTetMesh {
  std::vector<Vec3d> points;
  std::vector<Tet> tets;
  std::vector<std::size_t> tetLine;
  std::string source;  // file name or generator description, used in errors
};

// Renumbers the vertices along a Morton curve through their bounding box
// and sorts the tets by their smallest vertex (corner order, so orientation,
// kept). Returns the new id of every old vertex. A cache-friendly order for
// meshes whose numbering is not spatial (TetGen's Steiner points, files).
// A mesh with a non-finite point or a corner out of range, or whose extent
// is zero or not a normal double, is left as it is and the result is empty.
// Other faults buildTetMesh reports would name renumbered ids: validate
// with buildTetMesh first (loadSceneMesh does).
std::vector<uint32_t> reorderMorton(RawTetMesh& mesh);

struct TetMesh {
  // Vertices (hot: positions, velocities; cold: mass, flags).
  std::vector<Vec3f> restPos;
  std::vector<Vec3f> pos;
  std::vector<Vec3f> vel;
  std::vector<float> mass;
  std::vector<uint8_t> vertexValid;

  // Tetrahedra. Rest volumes in double: they are summed for the invariants.
  std::vector<Tet> tets;
  std::vector<double> tetRestVolume;
  std::vector<uint8_t> tetValid;
  std::vector<std::array<FaceTag, 4>> faceTag;  // tag of face i (opposite vertex i)

  std::string source;

  std::size_t vertexCount() const { return restPos.size(); }
  std::size_t tetCount() const { return tets.size(); }
  std::size_t validVertexCount() const;
  std::size_t validTetCount() const;
};

// What buildTetMesh changed while validating.
struct BuildReport {
  std::size_t reorientedTets = 0;  // inverted tets whose orientation was flipped
  std::size_t unusedVertices = 0;  // vertices referenced by no tet (kept, flagged invalid)
};

// Validates a raw mesh and turns it into a simulation mesh: coordinates must
// be finite, indices in range, every tet non-degenerate and unique. Inverted
// tets are re-oriented and counted in `report`. Throws csmfrac::Error naming
// the source, line and element on any failure. Masses use `density`.
TetMesh buildTetMesh(const RawTetMesh& raw, double density = 1.0, BuildReport* report = nullptr);

// Signed volume of (a, b, c, d); positive when d is on the side of (a, b, c)
// that kTetFaces orientation makes "inside".
double signedTetVolume(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d);
double signedTetVolume(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d);

// Recomputes every tet's rest volume and every vertex's mass:
// each valid tet gives density * volume / 4 to each of its vertices.
void computeRestVolumesAndMasses(TetMesh& mesh, double density);

double totalRestVolume(const TetMesh& mesh);  // sum over valid tets
double totalMass(const TetMesh& mesh);        // sum over valid vertices

// Compressed rows: items[offsets[i] .. offsets[i+1]) belong to row i.
// A row can be replaced after the build (setRow, for the local update of
// an adjacency after a cut); a replaced row, or one past the built rows,
// lives apart until the next full build. Rows past both are empty.
struct Csr {
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> items;
  std::vector<uint32_t> replaced;                // row -> 1 + index into replacedRows, 0: the built row
  std::vector<std::vector<uint32_t>> replacedRows;

  std::size_t rows() const { return std::max(offsets.size() - 1, replaced.size()); }
  const uint32_t* begin(std::size_t i) const {
    if (i < replaced.size() && replaced[i]) return replacedRows[replaced[i] - 1].data();
    return i + 1 < offsets.size() ? items.data() + offsets[i] : nullptr;
  }
  const uint32_t* end(std::size_t i) const {
    if (i < replaced.size() && replaced[i]) {
      const std::vector<uint32_t>& row = replacedRows[replaced[i] - 1];
      return row.data() + row.size();
    }
    return i + 1 < offsets.size() ? items.data() + offsets[i + 1] : nullptr;
  }
  std::size_t rowSize(std::size_t i) const { return std::size_t(end(i) - begin(i)); }
  void setRow(std::size_t i, std::vector<uint32_t> row) {
    if (replaced.size() <= i) replaced.resize(i + 1, 0);
    if (replaced[i] == 0) {
      replacedRows.push_back(std::move(row));
      replaced[i] = uint32_t(replacedRows.size());
    } else {
      replacedRows[replaced[i] - 1] = std::move(row);
    }
  }
};

// vertex -> valid tets containing it (ascending tet ids).
Csr buildVertexTets(const TetMesh& mesh);
// vertex -> vertices joined to it by an edge of a valid tet (ascending ids).
Csr buildOneRing(const TetMesh& mesh, const Csr& vertexTets);

// Boundary of the valid tets: faces that belong to exactly one valid tet,
// wound outward, with the tag and owning tet of each face.
struct BoundarySurface {
  std::vector<Tri> triangles;
  std::vector<FaceTag> tags;
  std::vector<uint32_t> ownerTet;
  std::vector<uint32_t> piece;  // piece id of each triangle (see computePieces)
};
BoundarySurface extractBoundary(const TetMesh& mesh);

// Connected components of valid tets (tets sharing a vertex are connected).
// Returns a piece id per tet (UINT32_MAX for invalid tets), ids numbered in
// order of their smallest tet id; `pieceCount` receives the number of pieces.
std::vector<uint32_t> computePieces(const TetMesh& mesh, uint32_t* pieceCount);

// Volume enclosed by a closed, outward-wound triangle surface (divergence theorem).
double enclosedVolume(const std::vector<Vec3f>& positions, const std::vector<Tri>& triangles);

// True when every edge of the triangles is used exactly twice, once in each
// direction (closed and consistently oriented).
bool isClosedOriented(const std::vector<Tri>& triangles);

}  // namespace csmfrac
