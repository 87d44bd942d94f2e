// Keeping a crack from cutting off crumbs (DESIGN.md §2 "Dense points").
#pragma once

#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

// Before separation: removes from `crackFaces` (sorted vertex triples)
// every face that bounds a would-be piece of rest volume below `minVolume`,
// so that piece stays joined to the side it touches instead of flying off
// as a crumb of a few tets. A would-be piece is a set of valid tets
// connected through shared faces that are not crack faces; each region tet
// next to a crack face is grown until its piece passes `minVolume` (cheap:
// a big side stops growing at once). `vertexTets` must describe the mesh as
// it is now (after the cut's edge splits). A removed face is tagged a plain
// face again on both its tets. Returns how many faces it removed.
std::size_t keepCrumbsJoined(TetMesh& mesh, const Csr& vertexTets, std::vector<Tri>& crackFaces,
                             double minVolume);

}  // namespace csmfrac
