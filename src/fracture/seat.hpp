// Seating, the first step of a plane cut (plane_cut.cpp): vertices next to
// the plane move onto it instead of their edges being split.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fracture/plane_cut.hpp"

namespace csmfrac {

// Moves region vertices onto the plane (CutOptions::seat) and marks them
// on it: side 0, distance 0. `distance` and `side` are the signed rest
// distances and sides of the region's vertices. Records the moved vertices
// and what they were (CutResult::seatedVertices, seatUndo, reshapedFrom).
void seatVertices(TetMesh& mesh, const std::vector<uint32_t>& regionTets, const CutOptions& options,
                  std::unordered_map<uint32_t, double>& distance, std::unordered_map<uint32_t, int>& side,
                  CutResult& result);

// Puts the seated vertices (positions, velocities) and the rest volumes of
// their tets back, for a cut that seated but split no edge and kept no
// crack face: the mesh is as before the cut.
void undoSeats(TetMesh& mesh, CutResult& result);

}  // namespace csmfrac
