// Cutting a tet mesh by a plane, in the rest frame (thesis §5.1–5.3,
// DESIGN.md §2 "Cutting the mesh").
#pragma once

#include <cstdint>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

struct CutPlane {
  Vec3d point;   // rest frame
  Vec3d normal;  // unit

  // Signed distance of rest position x, positive on the normal's side.
  double distance(const Vec3d& x) const { return dot(x - point, normal); }
};

struct CutOptions {
  // A vertex closer to the plane than snap * (its shortest region edge) is
  // taken to lie on it: no edge is split within that distance of its end,
  // so no sliver tets and no crowded new vertices (thesis §7.2).
  double snap = 0.05;
  // Seating (before snapping): a crossing edge the plane cuts within
  // seat of one end moves that end onto the plane, along the edge, in the
  // rest frame and now (position and velocity interpolated as a new vertex
  // would be), instead of splitting the edge. Only where the move keeps
  // every tet around the vertex at least 30% of its volume (at rest and now) and
  // changes no outer shape: the vertex is inside the mesh, or on a flat side
  // and moved along it, so the rest volume is kept exactly. The crack stays
  // flat (snapping tilts it by up to snap of an edge) and the tets next to
  // it are not slivers. 0: off.
  double seat = 0.0;
  // Whether a vertex on an outer (FaceTag::Surface) boundary face may be
  // seated; vertices on crack faces and inside may always be.
  bool seatOuterSurface = true;
  // Vertices that may not move (held by a handle: their rest position is
  // their target). Indexed by vertex; null: all may.
  const std::vector<uint8_t>* fixedVertices = nullptr;
  // The mesh's current vertex -> tets adjacency, if the caller keeps one:
  // the tets around the split edges are then looked up instead of found by
  // a scan of every tet (which makes a cut O(mesh)).
  const Csr* vertexTets = nullptr;
};

struct CutResult {
  std::vector<uint32_t> newVertices;    // one per split edge
  std::vector<std::array<uint32_t, 2>> newVertexEdge;  // the edge each came from
  std::vector<uint32_t> newTets;        // tets appended by the splits
  std::vector<uint32_t> killedTets;     // tets invalidated by the splits
  std::vector<Tri> crackFaces;          // faces on the plane between opposite region tets (sorted ids)
  std::size_t snappedVertices = 0;      // region vertices taken to lie on the plane (seated or snapped)
  std::vector<uint32_t> seatedVertices;  // vertices moved onto the plane (CutOptions::seat)
  struct SeatUndo {
    uint32_t vertex;
    Vec3f rest, pos, vel;  // before the move
  };
  std::vector<SeatUndo> seatUndo;  // per seated vertex, in order
  // The tets around the seated vertices, whose rest volumes changed (with
  // repeats; later splits of the same cut may kill some), each with its
  // rest volume before that move.
  std::vector<std::pair<uint32_t, double>> reshapedFrom;
  std::size_t splitEdges = 0;
  std::size_t skippedEdges = 0;         // crossing edges left whole: splitting would invert a tet in float
};

// Splits every region edge that the plane crosses (each once, in sorted
// order, in every valid tet holding it, so the mesh stays conforming) and
// finds the crack faces. New vertices get positions and velocities
// interpolated with the rest-frame edge parameter. Does not separate.
CutResult cutMesh(TetMesh& mesh, const CutPlane& plane, const std::vector<uint32_t>& regionTets,
                  const CutOptions& options);

// A crack that follows the faces already there: each valid region tet goes
// to the side of the plane its rest centroid is on, and every face shared by
// two region tets on opposite sides becomes a crack face (tagged, returned
// as sorted vertex triples). No vertex is added. This is the fallback for a
// cluster that is stretched past the threshold but whose plane cuts no edge
// and meets no face, typically a neighbourhood already refined by earlier
// cracks: without it such a cluster could never break.
std::vector<Tri> crackAlongFaces(TetMesh& mesh, const CutPlane& plane, const std::vector<uint32_t>& regionTets);

}  // namespace csmfrac
