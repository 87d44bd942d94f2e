// Is a surface closed? TetGen needs a closed surface: given one with a hole
// it fills nothing and reports only that it produced no tetrahedra, so the
// surface is checked before TetGen runs (mesh/tetgen_checks.cpp) and
// `csmfrac mesh info` reports the same counts. Every edge of a closed,
// manifold surface is shared by exactly two faces. The edges are counted by
// sorting one key per face side, so the check is O(n log n) and needs no
// hash map; holes are the connected sets of open edges (a union-find over
// their vertices).
#include "mesh/surface_edges.hpp"

#include <algorithm>
#include <string>

#include "core/union_find.hpp"

namespace csmfrac {
namespace {

// How many connected sets the open edges (as keys) make.
std::size_t countHoles(const std::vector<uint64_t>& openKeys) {
  std::vector<uint32_t> vertices;
  vertices.reserve(2 * openKeys.size());
  for (uint64_t key : openKeys) {
    vertices.push_back(uint32_t(key >> 32));
    vertices.push_back(uint32_t(key));
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  const auto local = [&](uint32_t v) {
    return uint32_t(std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin());
  };
  UnionFind sets(vertices.size());
  for (uint64_t key : openKeys) sets.unite(local(uint32_t(key >> 32)), local(uint32_t(key)));
  std::size_t holes = 0;
  for (uint32_t i = 0; i < vertices.size(); ++i) holes += sets.find(i) == i ? 1 : 0;
  return holes;
}

std::string counted(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

SurfaceEdgeCounts countEdgeKeys(std::vector<uint64_t> keys) {
  std::sort(keys.begin(), keys.end());
  SurfaceEdgeCounts counts;
  std::vector<uint64_t> openKeys;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    ++counts.edges;
    if (j - i == 1) openKeys.push_back(keys[i]);
    if (j - i > 2) ++counts.nonManifoldEdges;
    i = j;
  }
  counts.openEdges = openKeys.size();
  counts.holes = countHoles(openKeys);
  return counts;
}

SurfaceEdgeCounts countSurfaceEdges(const std::vector<Tri>& triangles) {
  return countEdgeKeys(polygonEdgeKeys(triangles));
}

std::string surfaceEdgeProblem(const SurfaceEdgeCounts& counts) {
  std::string problem;
  if (counts.openEdges > 0) {
    problem = "not closed: " + counted(counts.openEdges, "open edge", "open edges") + " in " +
              counted(counts.holes, "hole", "holes");
  }
  if (counts.nonManifoldEdges > 0) {
    if (!problem.empty()) problem += ", and ";
    problem += "not manifold: " + counted(counts.nonManifoldEdges, "edge", "edges") + " shared by more than two faces";
  }
  return problem;
}

}  // namespace csmfrac
