// A triangle's three vertex ids in ascending order, as a hash-map key, and
// the parity of the winding that sorting undid (two tets that share a face
// properly see it wound in opposite directions).
#pragma once

#include <cstdint>
#include <utility>

namespace csmfrac {

struct FaceKey {
  uint32_t a, b, c;
  bool operator==(const FaceKey&) const = default;
};

struct FaceKeyHash {
  std::size_t operator()(const FaceKey& k) const {
    uint64_t h = (uint64_t(k.a) * 73856093ull) ^ (uint64_t(k.b) * 19349663ull) ^ (uint64_t(k.c) * 83492791ull);
    return std::size_t(h ^ (h >> 29));
  }
};

// Sorted key of (a, b, c); `oddWinding` (optional) receives whether an odd
// number of swaps was needed, i.e. whether (a, b, c) winds opposite to the
// sorted order.
inline FaceKey sortedFaceKey(uint32_t a, uint32_t b, uint32_t c, bool* oddWinding = nullptr) {
  bool odd = false;
  if (a > b) { std::swap(a, b); odd = !odd; }
  if (b > c) { std::swap(b, c); odd = !odd; }
  if (a > b) { std::swap(a, b); odd = !odd; }
  if (oddWinding) *oddWinding = odd;
  return {a, b, c};
}

}  // namespace csmfrac
