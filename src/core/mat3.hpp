// 3x3 matrices and quaternions for the shape-matching kernels.
// Column-major (three column vectors), inline, host/device-ready: a device
// compiler takes this same header (tests/gpu checks that nvcc compiles it),
// so a GPU port computes what the CPU sweeps compute.
#pragma once

#include <algorithm>
#include <cmath>

#include "csmfrac/vec3.hpp"

namespace csmfrac {

template <typename T>
struct Mat3 {
  Vec3<T> c0{}, c1{}, c2{};  // columns

  CSM_HD static constexpr Mat3 identity() { return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }
  CSM_HD static constexpr Mat3 zero() { return {}; }
  CSM_HD static constexpr Mat3 diagonal(T a, T b, T c) { return {{a, 0, 0}, {0, b, 0}, {0, 0, c}}; }

  CSM_HD constexpr Vec3<T>& col(int j) { return j == 0 ? c0 : (j == 1 ? c1 : c2); }
  CSM_HD constexpr const Vec3<T>& col(int j) const { return j == 0 ? c0 : (j == 1 ? c1 : c2); }
  CSM_HD constexpr T operator()(int i, int j) const { return col(j)[i]; }
  CSM_HD constexpr T& operator()(int i, int j) { return col(j)[i]; }

  CSM_HD constexpr Vec3<T> row(int i) const { return {c0[i], c1[i], c2[i]}; }
  CSM_HD constexpr T trace() const { return c0.x + c1.y + c2.z; }
  CSM_HD constexpr Mat3 transposed() const { return {row(0), row(1), row(2)}; }
  CSM_HD constexpr T determinant() const { return dot(c0, cross(c1, c2)); }

  CSM_HD constexpr Mat3& operator+=(const Mat3& o) { c0 += o.c0; c1 += o.c1; c2 += o.c2; return *this; }
  CSM_HD constexpr Mat3& operator*=(T s) { c0 *= s; c1 *= s; c2 *= s; return *this; }

  // this += u * v^T (the shape-matching accumulations)
  CSM_HD constexpr void addOuter(const Vec3<T>& u, const Vec3<T>& v) {
    c0 += u * v.x;
    c1 += u * v.y;
    c2 += u * v.z;
  }

  template <typename U>
  CSM_HD constexpr Mat3<U> cast() const { return {c0.template cast<U>(), c1.template cast<U>(), c2.template cast<U>()}; }
};

using Mat3f = Mat3<float>;
using Mat3d = Mat3<double>;

template <typename T> CSM_HD constexpr Vec3<T> operator*(const Mat3<T>& m, const Vec3<T>& v) {
  return m.c0 * v.x + m.c1 * v.y + m.c2 * v.z;
}
template <typename T> CSM_HD constexpr Mat3<T> operator*(const Mat3<T>& a, const Mat3<T>& b) {
  return {a * b.c0, a * b.c1, a * b.c2};
}
template <typename T> CSM_HD constexpr Mat3<T> operator+(Mat3<T> a, const Mat3<T>& b) { return a += b; }
template <typename T> CSM_HD constexpr Mat3<T> operator*(Mat3<T> a, T s) { return a *= s; }

// Inverse via the adjugate; returns false (and leaves `out` untouched) when
// |det| <= eps * (scale of the matrix)^3.
template <typename T>
CSM_HD inline bool invert(const Mat3<T>& m, Mat3<T>& out, T relEps = T(1e-12)) {
  Vec3<T> r0 = cross(m.c1, m.c2), r1 = cross(m.c2, m.c0), r2 = cross(m.c0, m.c1);
  T det = dot(m.c0, r0);
  T scale = norm(m.c0) * norm(m.c1) * norm(m.c2);
  if (!(std::abs(det) > relEps * scale) || scale == T(0)) return false;
  T inv = T(1) / det;
  // rows of the inverse are r0, r1, r2 scaled.
  Mat3<T> t{r0 * inv, r1 * inv, r2 * inv};
  out = t.transposed();
  return true;
}

template <typename T>
struct Quat {
  T w = 1, x = 0, y = 0, z = 0;

  CSM_HD static inline Quat fromAxisAngle(const Vec3<T>& unitAxis, T angle) {
    T h = angle * T(0.5);
    T s = std::sin(h);
    return {std::cos(h), unitAxis.x * s, unitAxis.y * s, unitAxis.z * s};
  }

  CSM_HD inline Quat normalized() const {
    T n = std::sqrt(w * w + x * x + y * y + z * z);
    return n > T(0) ? Quat{w / n, x / n, y / n, z / n} : Quat{};
  }

  CSM_HD constexpr Mat3<T> toMatrix() const {
    T xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z, wx = w * x, wy = w * y, wz = w * z;
    return {{1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy)},
            {2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx)},
            {2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy)}};
  }

  // Quaternion of a (near-)rotation matrix, by the largest of the four
  // diagonal combinations (numerically safe for every angle). A general
  // matrix gives a rough guess, which is what a cold start needs.
  CSM_HD static inline Quat fromMatrix(const Mat3<T>& m) {
    T m00 = m(0, 0), m11 = m(1, 1), m22 = m(2, 2);
    T tr = m00 + m11 + m22;
    Quat q;
    if (tr >= m00 && tr >= m11 && tr >= m22) {
      T s = std::sqrt(std::max(tr + T(1), T(0))) * T(2);
      if (s < T(1e-12)) return Quat{};
      q = {T(0.25) * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s};
    } else if (m00 >= m11 && m00 >= m22) {
      T s = std::sqrt(std::max(T(1) + m00 - m11 - m22, T(0))) * T(2);
      if (s < T(1e-12)) return Quat{};
      q = {(m(2, 1) - m(1, 2)) / s, T(0.25) * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s};
    } else if (m11 >= m22) {
      T s = std::sqrt(std::max(T(1) + m11 - m00 - m22, T(0))) * T(2);
      if (s < T(1e-12)) return Quat{};
      q = {(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, T(0.25) * s, (m(1, 2) + m(2, 1)) / s};
    } else {
      T s = std::sqrt(std::max(T(1) + m22 - m00 - m11, T(0))) * T(2);
      if (s < T(1e-12)) return Quat{};
      q = {(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, T(0.25) * s};
    }
    return q.normalized();
  }
};

template <typename T> CSM_HD constexpr Quat<T> operator*(const Quat<T>& a, const Quat<T>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

using Quatf = Quat<float>;
using Quatd = Quat<double>;

}  // namespace csmfrac
