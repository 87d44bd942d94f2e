// The device the GPU tests run on: CSMFRAC_TEST_GPU (scripts/gpu-check.sh
// sets it to the hardware GPU), else 0 (lavapipe on CI).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <span>
#include <string>

#include "csmfrac/vec3.hpp"

namespace csmfrac::test {

// The largest distance between two position (or velocity) arrays.
inline double largestDifference(std::span<const Vec3f> a, std::span<const Vec3f> b) {
  double most = 0.0;
  for (std::size_t v = 0; v < a.size(); ++v) most = std::max(most, double(norm(a[v] - b[v])));
  return most;
}

inline int testGpu() {
  const char* text = std::getenv("CSMFRAC_TEST_GPU");
  return text && *text ? std::atoi(text) : 0;
}

}  // namespace csmfrac::test
