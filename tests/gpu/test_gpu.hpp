// The device the GPU tests run on: CSMFRAC_TEST_GPU (scripts/gpu-check.sh
// sets it to the hardware GPU), else 0 (lavapipe on CI).
#pragma once

#include <cstdlib>
#include <string>

namespace csmfrac::test {

inline int testGpu() {
  const char* text = std::getenv("CSMFRAC_TEST_GPU");
  return text && *text ? std::atoi(text) : 0;
}

}  // namespace csmfrac::test
