// Vertex adjacency of a tet mesh as compressed rows, and the overlay that
// lets a cut replace single rows without rebuilding the whole table. Kept
// out of the public headers: the world keeps its adjacency current; users
// read pieces and the surface instead.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Compressed rows: items[offsets[i] .. offsets[i+1]) belong to row i.
// A row can be replaced after the build (setRow, for the local update of
// an adjacency after a cut); a replaced row, or one past the built rows,
// lives apart until the next full build. Rows past both are empty.
struct Csr {
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> items;
  std::vector<uint32_t> replaced;                // row -> 1 + index into replacedRows, 0: the built row
  std::vector<std::vector<uint32_t>> replacedRows;

  std::size_t rows() const { return std::max(offsets.size() - 1, replaced.size()); }
  const uint32_t* begin(std::size_t i) const {
    if (i < replaced.size() && replaced[i]) return replacedRows[replaced[i] - 1].data();
    return i + 1 < offsets.size() ? items.data() + offsets[i] : nullptr;
  }
  const uint32_t* end(std::size_t i) const {
    if (i < replaced.size() && replaced[i]) {
      const std::vector<uint32_t>& row = replacedRows[replaced[i] - 1];
      return row.data() + row.size();
    }
    return i + 1 < offsets.size() ? items.data() + offsets[i + 1] : nullptr;
  }
  std::size_t rowSize(std::size_t i) const { return std::size_t(end(i) - begin(i)); }
  void setRow(std::size_t i, std::vector<uint32_t> row) {
    if (replaced.size() <= i) replaced.resize(i + 1, 0);
    if (replaced[i] == 0) {
      replacedRows.push_back(std::move(row));
      replaced[i] = uint32_t(replacedRows.size());
    } else {
      replacedRows[replaced[i] - 1] = std::move(row);
    }
  }
};

// vertex -> valid tets containing it (ascending tet ids).
Csr buildVertexTets(const TetMesh& mesh);
// vertex -> vertices joined to it by an edge of a valid tet (ascending ids).
Csr buildOneRing(const TetMesh& mesh, const Csr& vertexTets);

// The valid tets around each of `vertices`, ascending: read from
// `vertexTets` (the mesh's current adjacency) when given, else found by a
// scan of every tet. For the kernels that work on a few vertices of a cut.
std::unordered_map<uint32_t, std::vector<uint32_t>> incidentValidTets(const TetMesh& mesh,
                                                                      std::span<const uint32_t> vertices,
                                                                      const Csr* vertexTets);

}  // namespace csmfrac
