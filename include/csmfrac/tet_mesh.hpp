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
#include <span>
#include <string>
#include <vector>

#include "csmfrac/index.hpp"
#include "csmfrac/vec3.hpp"

namespace csmfrac {

using Tet = std::array<uint32_t, 4>;
using Tri = std::array<uint32_t, 3>;
// A texture coordinate (u, v), as OBJ's "vt" and glTF's TEXCOORD_0 hold it.
using TexCoord = std::array<float, 2>;
// A vertex added by a cut: the two ends of the edge it split, or, for a
// separation copy, its original twice (a copy of an edge vertex: that edge).
using VertexParents = std::array<uint32_t, 2>;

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
// The same with a density per tet (`tetDensity[t]`; empty: `density` for all).
void computeRestVolumesAndMasses(TetMesh& mesh, std::span<const double> tetDensity, double density);

double totalRestVolume(const TetMesh& mesh);  // sum over valid tets
double totalMass(const TetMesh& mesh);        // sum over valid vertices

// Boundary of the valid tets: faces that belong to exactly one valid tet,
// wound outward, with the tag and owning tet of each face.
struct BoundarySurface {
  std::vector<Tri> triangles;
  std::vector<FaceTag> tags;
  std::vector<uint32_t> ownerTet;
  // piece of each triangle: computePieces' number from extractBoundary, the
  // stable piece id from World::surface()
  std::vector<uint32_t> piece;
};
BoundarySurface extractBoundary(const TetMesh& mesh);

// Connected components of valid tets (tets sharing a vertex are connected).
// Returns a piece id per tet (kInvalidIndex for invalid tets), ids numbered in
// order of their smallest tet id; `pieceCount` receives the number of pieces.
std::vector<uint32_t> computePieces(const TetMesh& mesh, uint32_t* pieceCount);

// Volume enclosed by a closed, outward-wound triangle surface (divergence theorem).
double enclosedVolume(const std::vector<Vec3f>& positions, const std::vector<Tri>& triangles);

// True when every edge of the triangles is used exactly twice, once in each
// direction (closed and consistently oriented).
bool isClosedOriented(const std::vector<Tri>& triangles);

// The edges of a triangle surface, for telling whether it is closed. An
// edge used by one triangle only is open (it lies on the rim of a hole); one
// used by more than two is non-manifold. A hole is a connected set of open
// edges (a loop, or several loops that touch).
struct SurfaceEdgeCounts {
  std::size_t edges = 0;             // distinct edges
  std::size_t openEdges = 0;         // used by one triangle
  std::size_t holes = 0;             // connected sets of open edges
  std::size_t nonManifoldEdges = 0;  // used by more than two triangles
};
SurfaceEdgeCounts countSurfaceEdges(const std::vector<Tri>& triangles);

// "" for a closed, manifold surface; else what is wrong, in words:
// "not closed: 4 open edges in 1 hole", "not manifold: 1 edge shared by
// more than two faces", or both joined by ", and ".
std::string surfaceEdgeProblem(const SurfaceEdgeCounts& counts);

}  // namespace csmfrac
