// One sweep's test problem, shared by the sweep tests (CPU threads and
// batches, tests/sim/sweep_parallel_test.cpp; CPU against GPU,
// tests/gpu/vulkan_sweep_test.cpp): a 2 x 1 x 1 bar of 8 x 4 x 4 cells,
// twisted, stretched and shaken, held at x = 0.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "test_meshes.hpp"

namespace csmfrac::test {

struct SweepProblem {
  TetMesh mesh;
  std::vector<Vec3f> p;  // a twisted, stretched and shaken box
  std::vector<uint8_t> pinned;
};

inline SweepProblem makeSweepProblem() {
  SweepProblem pr{gridBox({0, 0, 0}, {2.0, 1.0, 1.0}, 8, 4, 4), {}, {}};
  std::mt19937 rng(77);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  for (const Vec3f& x : pr.mesh.restPos) {
    const float a = 0.3f * x.x;  // twist about x, growing along the bar
    pr.p.push_back(Vec3f{1.2f * x.x, std::cos(a) * x.y - std::sin(a) * x.z, std::sin(a) * x.y + std::cos(a) * x.z} +
                   Vec3f{noise(rng), noise(rng), noise(rng)});
    pr.pinned.push_back(x.x < 0.01f ? 1 : 0);
  }
  return pr;
}

}  // namespace csmfrac::test
