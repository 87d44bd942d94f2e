// Analytic eigen-decomposition of a symmetric 3x3 matrix, for the principal
// stretches of each cluster (thesis §4.3: the largest eigenvalue of S is the
// crack measure and its eigenvector the crack normal).
//
// Eigenvalues by the trigonometric solution of the characteristic cubic
// (Smith 1961); the eigenvector of the largest by the widest cross product of
// two rows of (S - lambda I). When the largest eigenvalue is (nearly) double,
// that cross product vanishes; then any unit vector orthogonal to the
// eigenvector of the smallest eigenvalue is an eigenvector, and we take one.
#pragma once

#include <cmath>

#include "core/mat3.hpp"

namespace csmfrac {

template <typename T>
struct SymEigen3 {
  Vec3<T> values;   // descending: values.x >= values.y >= values.z
  Vec3<T> maxVector;  // unit eigenvector of values.x
};

namespace detail {

// Widest cross product of two rows of (s - lambda I); returns its squared norm.
template <typename T>
CSM_HD inline T nullVector(const Mat3<T>& s, T lambda, Vec3<T>& out) {
  Vec3<T> r0{s(0, 0) - lambda, s(0, 1), s(0, 2)};
  Vec3<T> r1{s(1, 0), s(1, 1) - lambda, s(1, 2)};
  Vec3<T> r2{s(2, 0), s(2, 1), s(2, 2) - lambda};
  Vec3<T> c01 = cross(r0, r1), c02 = cross(r0, r2), c12 = cross(r1, r2);
  T n01 = squaredNorm(c01), n02 = squaredNorm(c02), n12 = squaredNorm(c12);
  if (n01 >= n02 && n01 >= n12) { out = c01; return n01; }
  if (n02 >= n12) { out = c02; return n02; }
  out = c12;
  return n12;
}

template <typename T>
CSM_HD inline Vec3<T> anyOrthogonal(const Vec3<T>& v) {
  Vec3<T> a = std::abs(v.x) < std::abs(v.y) ? (std::abs(v.x) < std::abs(v.z) ? Vec3<T>{1, 0, 0} : Vec3<T>{0, 0, 1})
                                            : (std::abs(v.y) < std::abs(v.z) ? Vec3<T>{0, 1, 0} : Vec3<T>{0, 0, 1});
  return normalized(cross(v, a));
}

}  // namespace detail

template <typename T>
CSM_HD inline SymEigen3<T> symmetricEigen(const Mat3<T>& s) {
  SymEigen3<T> out;
  T a00 = s(0, 0), a11 = s(1, 1), a22 = s(2, 2);
  T a01 = T(0.5) * (s(0, 1) + s(1, 0)), a02 = T(0.5) * (s(0, 2) + s(2, 0)), a12 = T(0.5) * (s(1, 2) + s(2, 1));
  Mat3<T> m{{a00, a01, a02}, {a01, a11, a12}, {a02, a12, a22}};
  T p1 = a01 * a01 + a02 * a02 + a12 * a12;
  T q = (a00 + a11 + a22) / T(3);
  T b00 = a00 - q, b11 = a11 - q, b22 = a22 - q;
  T p2 = b00 * b00 + b11 * b11 + b22 * b22 + T(2) * p1;
  T p = std::sqrt(p2 / T(6));
  T scale = std::abs(q) + p;
  if (!(p > T(1e-7) * scale) || p == T(0)) {
    // Isotropic: every direction is an eigenvector.
    out.values = {q, q, q};
    out.maxVector = {1, 0, 0};
    return out;
  }
  Mat3<T> b{{b00 / p, a01 / p, a02 / p}, {a01 / p, b11 / p, a12 / p}, {a02 / p, a12 / p, b22 / p}};
  T r = b.determinant() / T(2);
  r = r < T(-1) ? T(-1) : (r > T(1) ? T(1) : r);
  T phi = std::acos(r) / T(3);
  const T kTwoThirdsPi = T(2.0943951023931954923);
  T e1 = q + T(2) * p * std::cos(phi);
  T e3 = q + T(2) * p * std::cos(phi + kTwoThirdsPi);
  T e2 = T(3) * q - e1 - e3;
  // At a double root the trace identity can put e2 an ulp outside [e3, e1].
  e2 = e2 > e1 ? e1 : (e2 < e3 ? e3 : e2);
  out.values = {e1, e2, e3};

  Vec3<T> v;
  T n2 = detail::nullVector(m, e1, v);
  // Rows of (m - e1 I) have size ~ p; their cross product ~ p^2 * gap.
  T gapScale = p * p;
  if (n2 > T(1e-8) * gapScale * gapScale) {
    out.maxVector = v / std::sqrt(n2);
  } else {
    Vec3<T> w;
    T m2 = detail::nullVector(m, e3, w);
    out.maxVector = m2 > T(0) ? detail::anyOrthogonal(w / std::sqrt(m2)) : Vec3<T>{1, 0, 0};
  }
  return out;
}

}  // namespace csmfrac
