// The eight-lane rotation extraction against the scalar one: the same bits
// for every lane, on every path (settled, short Newton steps, and the lanes
// handed back to the scalar code: long steps, half turns, a zero matrix).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cstring>
#include <random>

#include "core/rotation_batch.hpp"
#include "core/rotation_extraction.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

Mat3f toMat3f(const Eigen::Matrix3d& e) {
  Mat3f m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = float(e(i, j));
  return m;
}

Quatf toQuatf(const Eigen::Matrix3d& r) {
  Eigen::Quaterniond q(r);
  return {float(q.w()), float(q.x()), float(q.y()), float(q.z())};
}

bool sameBits(const Quatf& a, const Quatf& b) { return std::memcmp(&a, &b, sizeof(Quatf)) == 0; }

// A cluster matrix A = R S and a warm start some angle away from R.
struct Sample {
  Mat3f a;
  Quatf start;
};

// kind picks the warm start's distance (0 .. 0.3 rad around the 0.25 rad
// step limit, up to nearly a half turn) and now and then a hard input.
Sample makeSample(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix3d r = test::randomRotation(rng);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) s(i, j) = s(j, i) = s(i, j) + 0.2 * (unit(rng) - 0.5);
  const double angles[] = {0.0, 1e-6, 1e-3, 0.05, 0.2 + 0.1 * unit(rng), 0.3, 1.0, 2.5, 3.1};
  const double angle = angles[std::size_t(kind) % std::size(angles)];
  Eigen::Matrix3d warm = Eigen::AngleAxisd(angle, test::randomUnit(rng)).toRotationMatrix() * r;
  Eigen::Matrix3d a = r * s;
  Sample out{toMat3f(a), toQuatf(warm)};
  switch (kind % 23) {
    case 3: out.a = toMat3f(-a); break;                       // inverted: no proper rotation fits well
    case 5: out.a = Mat3f{}; break;                           // every rotation is optimal
    case 7: out.a = toMat3f(a * 1e-9); break;                 // a tiny cluster
    case 11: out.a = toMat3f(a * 1e-31); break;               // below the zero-matrix threshold
    case 13: out.a(1, 2) = std::nanf(""); break;              // a NaN entry
    case 17: out.a(0, 0) = INFINITY; break;                   // an infinite entry
    case 19: out.start = Quatf{0.0f, 0.0f, 0.0f, 0.0f}; break;  // a zero warm start
    case 21: out.start = Quatf{2.0f, 0.5f, 0.0f, 0.0f}; break;  // not unit
    default: break;
  }
  return out;
}

TEST(CoreRotationBatch, EveryLaneMatchesTheScalarExtractionBitForBit) {
  std::mt19937 rng(808);
  std::uniform_int_distribution<int> kinds(0, 1000);
  int samples = 0, mismatches = 0, moved = 0;
  int batched[kRotationBatch] = {}, redone[kRotationBatch] = {};
  for (int maxIterations : {0, 1, 2, 3, 30}) {
    for (int round = 0; round < 400; ++round) {
      const int count = 1 + round % kRotationBatch;
      Mat3f a[kRotationBatch];
      Quatf batch[kRotationBatch], scalar[kRotationBatch];
      for (int i = 0; i < count; ++i) {
        const Sample s = makeSample(rng, kinds(rng));  // any kind in any lane
        a[i] = s.a;
        batch[i] = scalar[i] = s.start;
      }
      const int left = extractRotationBatch(a, batch, count, maxIterations);
      for (int i = 0; i < count; ++i) {
        const Quatf before = scalar[i];
        extractRotation(a[i], scalar[i], maxIterations);
        ++samples;
        if (!sameBits(batch[i], scalar[i])) ++mismatches;
        if (!sameBits(before, scalar[i])) ++moved;
        ++((left >> i) & 1 ? redone : batched)[i];
      }
    }
  }
  test::measured("samples", samples);
  test::measured("rotations that changed", moved);
  EXPECT_EQ(samples, 5 * 400 * 9 / 2);  // 400 rounds of 1..8 lanes (mean 4.5), 5 caps
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(moved, samples / 2);  // the samples do exercise the updates
  // Both paths ran in every lane (the scalar one for every lane with a cap
  // of 0, for long steps, inverted and non-finite inputs). Measured: 88 to
  // 745 batched, 324 to 2510 redone, lane 7 to lane 0.
  for (int i = 0; i < kRotationBatch; ++i) {
    EXPECT_GT(batched[i], 50) << "lane " << i;
    EXPECT_GT(redone[i], 50) << "lane " << i;
  }
}

TEST(CoreRotationBatch, NoLanesIsNothingToDo) {
  EXPECT_EQ(extractRotationBatch(nullptr, nullptr, 0, 2), 0);
}

}  // namespace
}  // namespace csmfrac
