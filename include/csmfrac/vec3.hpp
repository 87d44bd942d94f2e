// Small 3-vector used across the public API and the kernels.
// Plain aggregate, inline, and marked for host and device so that the CPU
// reference and a device port compute exactly the same expressions.
#pragma once

#include <cmath>

#if defined(__CUDACC__)
#define CSM_HD __host__ __device__
#else
#define CSM_HD
#endif

namespace csmfrac {

template <typename T>
struct Vec3 {
  T x{}, y{}, z{};

  CSM_HD constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  CSM_HD constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  CSM_HD constexpr Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  CSM_HD constexpr Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  CSM_HD constexpr Vec3& operator*=(T s) { x *= s; y *= s; z *= s; return *this; }

  template <typename U>
  CSM_HD constexpr Vec3<U> cast() const { return {U(x), U(y), U(z)}; }

  friend CSM_HD constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

using Vec3f = Vec3<float>;
using Vec3d = Vec3<double>;

template <typename T> CSM_HD constexpr Vec3<T> operator+(Vec3<T> a, const Vec3<T>& b) { return a += b; }
template <typename T> CSM_HD constexpr Vec3<T> operator-(Vec3<T> a, const Vec3<T>& b) { return a -= b; }
template <typename T> CSM_HD constexpr Vec3<T> operator-(const Vec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <typename T> CSM_HD constexpr Vec3<T> operator*(Vec3<T> a, T s) { return a *= s; }
template <typename T> CSM_HD constexpr Vec3<T> operator*(T s, Vec3<T> a) { return a *= s; }
template <typename T> CSM_HD constexpr Vec3<T> operator/(const Vec3<T>& a, T s) { return {a.x / s, a.y / s, a.z / s}; }

template <typename T> CSM_HD constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename T> CSM_HD constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename T> CSM_HD inline T norm(const Vec3<T>& a) { return std::sqrt(dot(a, a)); }
template <typename T> CSM_HD constexpr T squaredNorm(const Vec3<T>& a) { return dot(a, a); }
template <typename T> CSM_HD inline Vec3<T> normalized(const Vec3<T>& a) {
  T n = norm(a);
  return n > T(0) ? a / n : Vec3<T>{};
}
template <typename T> CSM_HD inline bool isFinite(const Vec3<T>& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace csmfrac
