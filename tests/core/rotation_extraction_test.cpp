// Rotation extraction (Müller et al. 2016) against the polar decomposition
// computed by SVD in double. A = R_true * S with S symmetric positive
// definite, so the polar rotation of A is R_true.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/rotation_extraction.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::randomRotation;
using test::randomUnit;
using test::rotationAngle;

template <typename T>
Eigen::Matrix3d toEigen(const Mat3<T>& m) {
  Eigen::Matrix3d e;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) e(i, j) = double(m(i, j));
  return e;
}

Mat3d fromEigen(const Eigen::Matrix3d& e) {
  Mat3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = e(i, j);
  return m;
}

// Polar rotation by SVD: R = U V^T, with the sign fix that keeps det R = +1.
Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& a) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1.0;
  return u * svd.matrixV().transpose();
}

// SPD matrix with eigenvalues drawn from [1, maxCondition] (so its condition
// number is at most maxCondition) in a random frame.
Eigen::Matrix3d randomSpd(std::mt19937& rng, double maxCondition) {
  std::uniform_real_distribution<double> eig(1.0, maxCondition);
  Eigen::Matrix3d q = randomRotation(rng);
  Eigen::Vector3d d(eig(rng), eig(rng), eig(rng));
  return q * d.asDiagonal() * q.transpose();
}

Eigen::Matrix3d randomSymmetric(std::mt19937& rng, double amplitude) {
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Eigen::Matrix3d d;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) d(i, j) = d(j, i) = u(rng);
  return d;
}

constexpr int kSamples = 2000;

// Cold start from the quaternion of A, as fitCluster does for a new cluster.
// A spans six orders of magnitude in scale (10^-3 .. 10^3).
TEST(CoreRotation, ColdStartMatchesSvdPolarDouble) {
  std::mt19937 rng(20190101);
  std::uniform_real_distribution<double> logScale(-3.0, 3.0);
  double worst = 0.0;
  int maxIterations = 0;
  for (int k = 0; k < kSamples; ++k) {
    Eigen::Matrix3d a = randomRotation(rng) * randomSpd(rng, 10.0) * std::pow(10.0, logScale(rng));
    Mat3d am = fromEigen(a);
    Quatd q = coldStartRotation(am);
    RotationExtraction r = extractRotation(am, q, 200);
    ASSERT_TRUE(r.converged) << "sample " << k;
    worst = std::max(worst, rotationAngle(toEigen(q.toMatrix()), polarRotation(a)));
    maxIterations = std::max(maxIterations, r.iterations);
  }
  test::measured("worst angle", worst);
  test::measured("most iterations", maxIterations);
  // Measured: 1.0e-6 rad with the default |omega| < 1e-6 stop, in at most 7
  // updates (Müller's plain step needed 52 on the same matrices).
  EXPECT_LT(worst, 1e-5);
  EXPECT_LE(maxIterations, 10);  // measured 7
}

// With a tighter stop the same iteration reaches the SVD answer to near
// double precision: the limit above is the stopping rule, not the method.
TEST(CoreRotation, TightToleranceReachesSvdPrecision) {
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    Eigen::Matrix3d a = randomRotation(rng) * randomSpd(rng, 10.0);
    Mat3d am = fromEigen(a);
    Quatd q = coldStartRotation(am);
    RotationExtraction r = extractRotation(am, q, 1000, 1e-13);
    ASSERT_TRUE(r.converged) << "sample " << k;
    worst = std::max(worst, rotationAngle(toEigen(q.toMatrix()), polarRotation(a)));
  }
  test::measured("worst angle", worst);
  EXPECT_LT(worst, 2e-12);  // measured 4.1e-13
}

// The float instantiation (the one the sweeps use) on the same kind of input.
TEST(CoreRotation, ColdStartMatchesSvdPolarFloat) {
  std::mt19937 rng(20190102);
  std::uniform_real_distribution<double> logScale(-3.0, 3.0);
  double worst = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    Eigen::Matrix3d a = randomRotation(rng) * randomSpd(rng, 10.0) * std::pow(10.0, logScale(rng));
    Mat3f am = fromEigen(a).cast<float>();
    Quatf q = coldStartRotation(am);
    RotationExtraction r = extractRotation(am, q, 200);
    ASSERT_TRUE(r.converged) << "sample " << k;
    worst = std::max(worst, rotationAngle(toEigen(q.toMatrix()), polarRotation(a)));
  }
  test::measured("worst angle", worst);
  // As good as double: the limit is the same stop rule, not float round-off.
  EXPECT_LT(worst, 1e-5);  // measured 4.3e-6
}

// The answer must not depend on the units of A: cluster matrices scale with
// mass * length^2, which is ~1e-12 for a millimetre-sized object.
TEST(CoreRotation, ScaleInvariant) {
  for (double scale : {1e-15, 1e-12, 1e-9, 1.0, 1e6}) {
    std::mt19937 rng(99);
    double worstDouble = 0.0, worstFloat = 0.0;
    for (int k = 0; k < 500; ++k) {
      Eigen::Matrix3d a = randomRotation(rng) * randomSpd(rng, 3.0) * scale;
      Mat3d am = fromEigen(a);
      Quatd qd = coldStartRotation(am);
      extractRotation(am, qd, 200);
      worstDouble = std::max(worstDouble, rotationAngle(toEigen(qd.toMatrix()), polarRotation(a)));
      Mat3f af = am.cast<float>();
      Quatf qf = coldStartRotation(af);
      extractRotation(af, qf, 200);
      worstFloat = std::max(worstFloat, rotationAngle(toEigen(qf.toMatrix()), polarRotation(a)));
    }
    test::measured("double at scale " + testing::PrintToString(scale), worstDouble);
    test::measured("float at scale " + testing::PrintToString(scale), worstFloat);
    // Measured <= 2.2e-6 at every scale, in both precisions. With the old
    // absolute 1e-9 guard in the update's denominator: 1.7 rad at 1e-12.
    EXPECT_LT(worstDouble, 1e-5) << "scale " << scale;
    EXPECT_LT(worstFloat, 1e-5) << "scale " << scale;
  }
}

// Warm start, as in the simulation: last step's rotation, then a small
// rotation increment (<= 0.05 rad) and a small stretch change (<= 0.01).
// With the Newton-scaled step the error is squared by every update, so
// three updates reach |omega| < 1e-6 (Müller's plain step, which contracts
// the error by only ~1/3 per update, needed up to 12 here).
TEST(CoreRotation, WarmStartSmallIncrement) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0.0;
  int most = 0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix3d r0 = randomRotation(rng);
    Eigen::Matrix3d s0 = randomSpd(rng, 1.5);
    Mat3d a0 = fromEigen(r0 * s0);
    Quatd previous = coldStartRotation(a0);
    ASSERT_TRUE(extractRotation(a0, previous, 1000, 1e-12).converged);

    double increment = 0.05 * unit(rng);
    Eigen::Matrix3d r1 = Eigen::AngleAxisd(increment, randomUnit(rng)).toRotationMatrix() * r0;
    Eigen::Matrix3d a1 = r1 * (s0 + randomSymmetric(rng, 0.01));
    Eigen::Matrix3d reference = polarRotation(a1);

    Quatd q = previous;
    RotationExtraction r = extractRotation(fromEigen(a1), q, 3);
    ASSERT_TRUE(r.converged) << "sample " << k << " increment " << increment;
    most = std::max(most, r.iterations);
    worst = std::max(worst, rotationAngle(toEigen(q.toMatrix()), reference));
  }
  test::measured("most updates to converge", most);
  test::measured("worst angle", worst);
  EXPECT_LE(most, 3);  // measured 2
  EXPECT_LT(worst, 1e-5);
}

// The increments for which "converged within 3 updates" does hold: a step
// within 1e-5 rad of the previous rotation (a slowly turning cluster, or a
// later sweep of the same step).
TEST(CoreRotation, WarmStartTinyIncrementConvergesInThree) {
  std::mt19937 rng(4343);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int most = 0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix3d r0 = randomRotation(rng);
    Eigen::Matrix3d s0 = randomSpd(rng, 1.5);
    Quatd previous = coldStartRotation(fromEigen(r0 * s0));
    ASSERT_TRUE(extractRotation(fromEigen(r0 * s0), previous, 1000, 1e-12).converged);
    Eigen::Matrix3d a1 =
        Eigen::AngleAxisd(1e-5 * unit(rng), randomUnit(rng)).toRotationMatrix() * r0 * (s0 + randomSymmetric(rng, 1e-6));
    Quatd q = previous;
    RotationExtraction r = extractRotation(fromEigen(a1), q, 3);
    EXPECT_TRUE(r.converged) << "sample " << k;
    most = std::max(most, r.iterations);
    EXPECT_LT(rotationAngle(toEigen(q.toMatrix()), polarRotation(a1)), 2e-6) << "sample " << k;
  }
  test::measured("most updates", most);
}

// Symmetric positive definite A: the polar rotation is the identity, found
// exactly from either start.
TEST(CoreRotation, SpdInputGivesIdentity) {
  std::mt19937 rng(5);
  for (int k = 0; k < 200; ++k) {
    Mat3d a = fromEigen(randomSpd(rng, 10.0));
    Quatd fromIdentity{};
    EXPECT_TRUE(extractRotation(a, fromIdentity, 50).converged);
    Quatd cold = coldStartRotation(a);
    EXPECT_TRUE(extractRotation(a, cold, 50).converged);
    for (const Quatd& q : {fromIdentity, cold}) {
      Eigen::Matrix3d r = toEigen(q.toMatrix());
      EXPECT_LT((r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15) << "sample " << k;  // asked: 1e-6
    }
  }
}

// A symmetric but indefinite matrix is the fixed point the plain iteration
// cannot leave (every r_i x a_i vanishes); the half-turn escape must find
// the rotation.
TEST(CoreRotation, HalfTurnFromIdentity) {
  Mat3d a = Mat3d::diagonal(-1, -1, 1);
  Quatd q{};
  EXPECT_TRUE(extractRotation(a, q, 50).converged);
  EXPECT_LT(rotationAngle(toEigen(q.toMatrix()), toEigen(a)), 1e-12);

  std::mt19937 rng(180);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix3d r = Eigen::AngleAxisd(M_PI, randomUnit(rng)).toRotationMatrix();
    Quatd qk{};
    EXPECT_TRUE(extractRotation(fromEigen(r), qk, 100).converged);
    worst = std::max(worst, rotationAngle(toEigen(qk.toMatrix()), r));
  }
  test::measured("worst angle", worst);
  EXPECT_LT(worst, 1e-12);  // measured 6.1e-16: one half turn about the eigenvector lands on it
}

// Half turn times a stretch, from the identity: here the iteration can also
// settle on a saddle of tr(R^T A) (R^T A symmetric with two negative
// eigenvalues whose eigenvectors are not coordinate axes). Condition up to
// 10 made 2.4% of such starts end exactly 180 degrees off before the fix.
TEST(CoreRotation, HalfTurnTimesStretchFromIdentity) {
  for (double condition : {1.0, 2.0, 10.0}) {
    std::mt19937 rng(1800 + int(condition));
    double worst = 0.0;
    for (int k = 0; k < 1000; ++k) {
      Eigen::Matrix3d a = Eigen::AngleAxisd(M_PI, randomUnit(rng)).toRotationMatrix() * randomSpd(rng, condition);
      Quatd q{};
      RotationExtraction r = extractRotation(fromEigen(a), q, 200);
      EXPECT_TRUE(r.converged) << "condition " << condition << " sample " << k;
      worst = std::max(worst, rotationAngle(toEigen(q.toMatrix()), polarRotation(a)));
    }
    test::measured("condition " + testing::PrintToString(condition), worst);
    EXPECT_LT(worst, 1e-5) << "condition " << condition;  // measured 8.2e-16, 1.8e-6, 2.8e-6
  }
}

// A saddle given directly: R^T A = Q diag(-2, -1, 8) Q^T with Q a generic
// rotation, started at R = I. Every coordinate pair sum r_j.a_j + r_k.a_k
// is positive, yet the identity is not the maximum.
TEST(CoreRotation, EscapesSaddleNotAlignedWithAxes) {
  std::mt19937 rng(31);
  for (int k = 0; k < 100; ++k) {
    Eigen::Matrix3d qf = randomRotation(rng);
    Eigen::Matrix3d m = qf * Eigen::Vector3d(-2.0, -1.0, 8.0).asDiagonal() * qf.transpose();
    Quatd q{};
    extractRotation(fromEigen(m), q, 100);
    Eigen::Matrix3d r = toEigen(q.toMatrix());
    // The maximum of tr(R^T A) is the sum of singular values, 11.
    EXPECT_NEAR((r.transpose() * m).trace(), 11.0, 1e-9) << "sample " << k;
    EXPECT_LT(rotationAngle(r, polarRotation(m)), 1e-5) << "sample " << k;
  }
}

// Inverted clusters (det A < 0) from arbitrary starts: the best rotation
// maximizes tr(R^T A) = s1 + s2 - s3 (SVD with the smallest singular value
// flipped). Plain Müller steps swung between two states here for ~1% of
// such matrices; with the half-turn escape every start gets there quickly.
TEST(CoreRotation, InvertedMatricesFromRandomStarts) {
  std::mt19937 rng(99);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int far = 0, mostUpdates = 0;
  double worstGap = 0.0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 9; ++i) m.data()[i] = gauss(rng);
    if (m.determinant() > 0) m.col(0) = -m.col(0);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(m);
    Eigen::Vector3d sv = svd.singularValues();
    const double best = sv(0) + sv(1) - sv(2);
    Eigen::Quaterniond start = Eigen::Quaterniond::UnitRandom();
    Quatd q{start.w(), start.x(), start.y(), start.z()};
    Mat3d a = fromEigen(m);
    RotationExtraction res = extractRotation(a, q, 200);
    ASSERT_TRUE(res.converged) << "sample " << k;
    mostUpdates = std::max(mostUpdates, res.iterations);
    Mat3d r = q.toMatrix();
    double gap = (best - (dot(r.c0, a.c0) + dot(r.c1, a.c1) + dot(r.c2, a.c2))) / best;
    worstGap = std::max(worstGap, gap);
    if (gap > 1e-9) ++far;
  }
  test::measured("worst relative gap", worstGap);
  test::measured("most updates", mostUpdates);
  EXPECT_EQ(far, 0);
  EXPECT_LT(worstGap, 1e-9);   // measured 4e-13
  EXPECT_LE(mostUpdates, 12);  // measured 9
}

// The case the review found cycling: two states, tr(R^T A) up and down.
TEST(CoreRotation, ReviewCycleCaseConverges) {
  Eigen::Matrix3d m;
  m << -1.6373, -0.7802, 0.3425, 1.8832, -0.7131, 1.9238, -0.2004, -1.0206, -1.2400;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m);
  Eigen::Vector3d sv = svd.singularValues();
  const double best = m.determinant() < 0 ? sv(0) + sv(1) - sv(2) : sv.sum();
  Quatd q = Quatd{0.0427, 0.1930, 0.6668, -0.7186}.normalized();
  Mat3d a = fromEigen(m);
  RotationExtraction res = extractRotation(a, q, 100);
  Mat3d r = q.toMatrix();
  EXPECT_TRUE(res.converged);
  EXPECT_NEAR(dot(r.c0, a.c0) + dot(r.c1, a.c1) + dot(r.c2, a.c2), best, 1e-6 * best);
}

TEST(CoreRotation, ZeroMatrixLeavesStartUnchanged) {
  Quatd q = Quatd::fromAxisAngle({0.0, 0.6, 0.8}, 0.3);
  Quatd start = q;
  RotationExtraction r = extractRotation(Mat3d::zero(), q, 10);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(q.w, start.w);
  EXPECT_EQ(q.x, start.x);
  EXPECT_EQ(q.y, start.y);
  EXPECT_EQ(q.z, start.z);
}

}  // namespace
}  // namespace csmfrac
