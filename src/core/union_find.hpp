// Disjoint sets over 0..n-1 with path halving. Uniting always keeps the
// smaller root, so labels do not depend on the order of the unions.
#pragma once

#include <cstdint>
#include <numeric>
#include <vector>

namespace csmfrac {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : m_parent(n) { std::iota(m_parent.begin(), m_parent.end(), 0u); }

  uint32_t find(uint32_t x) {
    while (m_parent[x] != x) x = m_parent[x] = m_parent[m_parent[x]];
    return x;
  }

  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    m_parent[b] = a;
  }

 private:
  std::vector<uint32_t> m_parent;
};

}  // namespace csmfrac
