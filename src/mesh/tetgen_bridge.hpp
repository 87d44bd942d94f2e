// The one place that talks to the TetGen library. Both the surface path
// (tetrahedralize) and the box generator feed it a piecewise linear complex;
// the generator needs real quad facets, which TriangleSurface cannot express
// (splitting a box face into triangles would pin the diagonal as a segment).
#pragma once

#include <string>
#include <vector>

#include "csmfrac/generators.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Tetrahedralizes the volume bounded by `facets` (each one planar polygon of
// indices into `points`) with TetGen `switches` ("Q" is added), under
// `limits`. Tets come out positively oriented. Throws Error(Mesh) naming
// `source` when the switches are not valid (mesh/tetgen_checks.hpp), when
// the facets do not make a closed, manifold surface, when the volume bound alone means more than kMaxTetGenTets tets, when TetGen
// runs past its time or memory budget, or when it fails.
RawTetMesh tetrahedralizePolygons(const std::vector<Vec3d>& points,
                                  const std::vector<std::vector<uint32_t>>& facets, const std::string& switches,
                                  const std::string& source, const TetGenLimits& limits = {});

}  // namespace csmfrac
