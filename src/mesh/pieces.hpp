// Piece labels of vertices: the whole mesh at once, and kept current
// through a cut without labelling the whole mesh again (no O(mesh) work per
// fracture event). computePieces (per tet) is in the public tet_mesh.hpp.
#pragma once

#include <cstdint>
#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

// The piece of every vertex, as computePieces numbers them (kInvalidIndex
// for a vertex in no valid tet).
void labelVertexPieces(const TetMesh& mesh, std::vector<uint32_t>& vertexPiece, uint32_t& pieceCount);

// After a cut of piece `piece` (the labels are current for every vertex
// that existed before it): new vertices get `piece`, and where the crack
// split the piece, every part but one gets a new label (`pieceCount`
// grows). `seeds` are the vertices the separation touched (copies and
// their originals): each part holds one of them. From each seed a search
// runs over the vertex-tet graph, all of them in turn one vertex at a
// time; searches that meet are joined, and a set of joined searches that
// runs out of vertices is a closed part. The search stops once at most one
// set is still open, so its cost is about the size of the parts cut off
// (plus the neighbourhood where the searches meet), not of the mesh.
void splitPiecesAfterCut(const TetMesh& mesh, const Csr& vertexTets, const std::vector<uint32_t>& seeds,
                         uint32_t piece, std::vector<uint32_t>& vertexPiece, uint32_t& pieceCount);

}  // namespace csmfrac
