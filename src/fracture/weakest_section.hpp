// Where a new crack crosses a piece: through the weakest section near the
// cluster that starts it (fracture_selection.cpp, crackPlaneFor).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "fracture/plane_cut.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

// The rest area of the section of the mesh by `plane` that the crossing
// tets among `seeds` belong to: they and every crossing tet joined to them
// through shared vertices (a copied crack face joins nothing). A tet with a
// face in the plane counts half that face where a tet on its other side
// has it too (that tet counts the other half), and none of a surface or
// crack face. Infinite where no seed crosses the plane, or where nothing
// but surface lies in it. Invalid tets are no part of it. `mark` is
// scratch, one entry per tet (grown as needed), left all zero.
double sectionArea(const TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> seeds, const CutPlane& plane,
                   std::vector<uint8_t>& mark);

// `plane` moved along its normal into the neck nearest it: to where the
// section through `seeds` is smallest, trying `steps` (at least 1) even
// moves each way up to `reach`. A move is taken only to a section within
// kSectionTie of the smallest tried and more than kSectionTie smaller than
// the unmoved one, and only into a neck: beyond the run of such smallest
// sections round it, the section is wider on both sides (one more try past
// reach shows whether it widens there). The shortest such move wins, so a
// uniform bar keeps its plane, and no plane moves towards a body's end or
// corner. Sections stop where the plane crosses no seed, which bounds the
// move too.
CutPlane weakestSection(const TetMesh& mesh, const Csr& vertexTets, std::span<const uint32_t> seeds,
                        const CutPlane& plane, double reach, int steps);

// Sections within this share of each other count as equal.
inline constexpr double kSectionTie = 0.01;

}  // namespace csmfrac
