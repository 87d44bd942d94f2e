// Compaction of a mesh whose cuts left invalid tets and vertices behind
// (thesis §5.4, §6.2: invalidate, don't delete; compact now and then).
#pragma once

#include <cstdint>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {


struct CompactionMap {
  std::vector<uint32_t> vertex;  // old vertex id -> new id, or kInvalidIndex
  std::vector<uint32_t> tet;     // old tet id -> new id, or kInvalidIndex
};

// Drops invalid tets and vertices. New ids keep the old order (the maps are
// monotonic), so everything that depends only on order (cluster order, the
// sorted edge splits of the next cut, piece numbering) is unchanged.
CompactionMap compactMesh(TetMesh& mesh);

}  // namespace csmfrac
