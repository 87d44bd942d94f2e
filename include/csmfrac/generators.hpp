// Meshes made in code (the mesh layer): a single tet, a structured grid
// box, and a box tetrahedralized by the TetGen library.
#pragma once

#include <string>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

inline constexpr const char* kDefaultTetGenSwitches = "pq1.414";

RawTetMesh makeSingleTet(double edgeLength = 1.0);  // regular tet standing on a face, apex up (+y)
// Structured grid box without TetGen: nx*ny*nz cells of 6 tets each,
// spanning [origin, origin + size].
RawTetMesh makeGridBox(const Vec3d& origin, const Vec3d& size, int nx, int ny, int nz);
// Box [origin, origin + size] tetrahedralized by TetGen with `switches`.
RawTetMesh makeTetGenBox(const Vec3d& origin, const Vec3d& size, const std::string& switches);

}  // namespace csmfrac
