// Analytic 3x3 symmetric eigen-decomposition against Eigen's
// SelfAdjointEigenSolver (double), plus the repeated-eigenvalue cases where
// the eigenvector of the largest eigenvalue is not unique.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/sym_eigen3.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

template <typename T>
Mat3<T> fromEigen(const Eigen::Matrix3d& e) {
  Mat3<T> m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = T(e(i, j));
  return m;
}

template <typename T>
Eigen::Vector3d toEigen(const Vec3<T>& v) {
  return {double(v.x), double(v.y), double(v.z)};
}

Eigen::Matrix3d randomSymmetric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d s;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) s(i, j) = s(j, i) = u(rng);
  return s;
}

struct Errors {
  double value = 0.0;    // max |lambda - ref| / max |ref|
  double vector = 0.0;   // max 1 - |v . v_ref| over samples with a clear gap
  double residual = 0.0; // max |S v - lambda v| / max |ref|
};

template <typename T>
Errors compareWithEigen(int samples, unsigned seed, double minRelativeGap) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> logScale(-3.0, 3.0);
  Errors e;
  for (int k = 0; k < samples; ++k) {
    Eigen::Matrix3d s = randomSymmetric(rng) * std::pow(10.0, logScale(rng));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ref(s);
    Eigen::Vector3d refValues = ref.eigenvalues().reverse();  // descending
    double size = refValues.cwiseAbs().maxCoeff();
    SymEigen3<T> ours = symmetricEigen(fromEigen<T>(s));
    e.value = std::max(e.value, (toEigen(ours.values) - refValues).cwiseAbs().maxCoeff() / size);
    Eigen::Vector3d v = toEigen(ours.maxVector);
    EXPECT_NEAR(v.norm(), 1.0, 1e-6) << "sample " << k;
    e.residual = std::max(e.residual, (s * v - refValues(0) * v).norm() / size);
    if ((refValues(0) - refValues(1)) / size > minRelativeGap)
      e.vector = std::max(e.vector, 1.0 - std::abs(v.dot(ref.eigenvectors().col(2))));
  }
  return e;
}

TEST(CoreSymEigen, MatchesSelfAdjointSolverDouble) {
  Errors e = compareWithEigen<double>(5000, 1234, 1e-3);
  test::measured("value", e.value);
  test::measured("vector", e.vector);
  test::measured("residual", e.residual);
  EXPECT_LT(e.value, 1e-12);     // measured 1.2e-14 (bound asked for: 1e-5)
  EXPECT_LT(e.vector, 1e-12);    // measured 7.8e-16 (asked for: 1 - |dot| < 1e-6)
  EXPECT_LT(e.residual, 1e-12);  // measured 3.8e-15
}

// The sweeps run in float; values lose about sqrt(eps) only near a double
// root, which the relative value bound covers.
TEST(CoreSymEigen, MatchesSelfAdjointSolverFloat) {
  Errors e = compareWithEigen<float>(5000, 4321, 1e-2);
  test::measured("value", e.value);
  test::measured("vector", e.vector);
  test::measured("residual", e.residual);
  EXPECT_LT(e.value, 5e-6);     // measured 2.4e-6
  EXPECT_LT(e.vector, 1e-6);     // measured 1.2e-7
  EXPECT_LT(e.residual, 5e-6);   // measured 1.0e-6
}

// Largest eigenvalue double (or triple): any unit vector of its eigenspace
// is a right answer; check S v = lambda v, in the given frame and rotated.
//
// The characteristic-cubic method is ill-conditioned at a double root: the
// computed values there carry an error of about sqrt(eps) * spread (~1e-4 in
// float, ~1e-8 in double), though the eigenvector stays accurate. For the
// fracture test (lambda_max against 1.27 or 1.5) the float error is harmless.
TEST(CoreSymEigen, RepeatedEigenvalues) {
  const Eigen::Vector3d cases[] = {{2, 2, 1}, {1, 1, 1}, {3, 1, 1}, {-1, -1, -3}, {5, 5, 5}, {2, 2, 2 - 1e-9}};
  std::mt19937 rng(77);
  double worstValue[2] = {0, 0}, worstMaxValue[2] = {0, 0}, worstResidual[2] = {0, 0};
  for (const Eigen::Vector3d& d : cases) {
    for (int k = 0; k < 50; ++k) {
      Eigen::Matrix3d q = k == 0 ? Eigen::Matrix3d::Identity() : test::randomRotation(rng);
      Eigen::Matrix3d s = q * d.asDiagonal() * q.transpose();
      for (int precision = 0; precision < 2; ++precision) {
        Eigen::Vector3d values, v;
        if (precision == 0) {
          SymEigen3<double> e = symmetricEigen(fromEigen<double>(s));
          values = toEigen(e.values);
          v = toEigen(e.maxVector);
        } else {
          SymEigen3<float> e = symmetricEigen(fromEigen<float>(s));
          values = toEigen(e.values);
          v = toEigen(e.maxVector);
        }
        double size = d.cwiseAbs().maxCoeff();
        EXPECT_NEAR(v.norm(), 1.0, 1e-6);
        // Sorted even at a double root, where the trace identity used to put
        // the middle value an ulp above the largest.
        EXPECT_GE(values(0), values(1)) << d.transpose() << " frame " << k << " precision " << precision;
        EXPECT_GE(values(1), values(2)) << d.transpose() << " frame " << k << " precision " << precision;
        worstValue[precision] = std::max(worstValue[precision], (values - d).cwiseAbs().maxCoeff() / size);
        worstMaxValue[precision] = std::max(worstMaxValue[precision], std::abs(values(0) - d(0)) / size);
        worstResidual[precision] = std::max(worstResidual[precision], (s * v - d(0) * v).norm() / size);
      }
    }
  }
  for (int precision = 0; precision < 2; ++precision) {
    std::string p = precision == 0 ? "double" : "float";
    test::measured(p + " value error", worstValue[precision]);
    test::measured(p + " largest value error", worstMaxValue[precision]);
    test::measured(p + " residual", worstResidual[precision]);
  }
  // Measured: double 5.4e-9 (values), 4.9e-10 (residual); float 9.9e-5,
  // 8.3e-5. Bounds: a few sqrt(eps).
  EXPECT_LT(worstValue[0], 5e-8);
  EXPECT_LT(worstMaxValue[0], 5e-8);
  EXPECT_LT(worstResidual[0], 5e-8);
  EXPECT_LT(worstValue[1], 3e-4);
  EXPECT_LT(worstMaxValue[1], 3e-4);
  EXPECT_LT(worstResidual[1], 3e-4);
}

// The stretch of a cluster at rest is I plus float noise; its largest
// principal stretch must read as 1 (thesis thresholds are 1.27 and 1.5).
TEST(CoreSymEigen, NearIdentityStretch) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-1e-6, 1e-6);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) s(i, j) += noise(rng);  // not even symmetric: the solver symmetrizes
    SymEigen3<float> e = symmetricEigen(fromEigen<float>(s));
    Eigen::Vector3d v = toEigen(e.values);
    EXPECT_GE(v(0), v(1));
    EXPECT_GE(v(1), v(2));
    worst = std::max(worst, (v - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff());
  }
  test::measured("near identity", worst);
  EXPECT_LT(worst, 1e-5);  // measured 1.9e-6
}

}  // namespace
}  // namespace csmfrac
