// Separating a mesh along crack faces (DESIGN.md §2 "Cutting the mesh" 4).
#pragma once

#include <vector>

#include "csmfrac/tet_mesh.hpp"
#include "mesh/adjacency.hpp"

namespace csmfrac {

struct SeparationResult {
  std::vector<uint32_t> copies;     // vertices added
  std::vector<uint32_t> copyOf;     // copies[i] duplicates copyOf[i]
  std::size_t crackFaces = 0;       // crack faces opened (some may be glued back, see the .cpp)
};

// For every vertex on a crack face, groups its valid tets into components
// connected through faces that hold the vertex and are not crack faces; the
// component with the smallest tet keeps the vertex, each other gets a copy
// (same rest and current position and velocity). At a crack front the tets
// around a vertex stay connected, so nothing is copied there and a partial
// crack keeps a closed surface. `crackFaces` holds sorted vertex triples.
// `vertexTets`, when given, must be the mesh's current vertex -> tets
// adjacency (ascending tet ids); it spares a scan of every tet.
SeparationResult separateAlongCrack(TetMesh& mesh, const std::vector<Tri>& crackFaces,
                                    const Csr* vertexTets = nullptr);

}  // namespace csmfrac
