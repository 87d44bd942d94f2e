// Closedness of a surface given as polygons of any size (TetGen's facets),
// by the edges they share; countSurfaceEdges() in csmfrac/tet_mesh.hpp is
// the same count for triangles.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// One key per polygon side, the smaller vertex id in the high half, so that
// both windings of an edge give the same key. Sides from a vertex to itself
// are left out.
template <typename Polygons>
std::vector<uint64_t> polygonEdgeKeys(const Polygons& polygons) {
  std::vector<uint64_t> keys;
  for (const auto& polygon : polygons) {
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      uint64_t a = polygon[i], b = polygon[(i + 1) % n];
      if (a == b) continue;
      if (b < a) std::swap(a, b);
      keys.push_back((a << 32) | b);
    }
  }
  return keys;
}

// The counts from every side's key (sorted here).
SurfaceEdgeCounts countEdgeKeys(std::vector<uint64_t> keys);

}  // namespace csmfrac
