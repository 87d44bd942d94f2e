// Four-float vectors (GCC/Clang vector extensions) for the member loops of
// the sweeps: a Vec3f travels as (x, y, z, 0) and each line of Vec3 code
// becomes one vector instruction. Every lane does exactly the arithmetic
// the scalar Vec3 code does, in the same order, so results are bit-identical
// to it. Host code only (the GPU kernels use Vec3 directly).
#pragma once

#include <cstring>

#include "csmfrac/vec3.hpp"

namespace csmfrac::simd {

using f4 = float __attribute__((vector_size(16)));

inline f4 load3(const Vec3f& v) {
  f4 r = {v.x, v.y, v.z, 0.0f};
  return r;
}
inline void store3(Vec3f& out, f4 v) {
  out.x = v[0];
  out.y = v[1];
  out.z = v[2];
}
inline f4 splat(float s) {
  f4 r = {s, s, s, s};
  return r;
}

// Columns of a 3x3 matrix (Mat3::c0, c1, c2) as vectors.
struct Cols {
  f4 c0, c1, c2;
};
// m q + t, as Mat3 * Vec3 + Vec3 computes it: ((c0 qx + c1 qy) + c2 qz) + t.
inline f4 transform(const Cols& m, const Vec3f& q, f4 t) {
  return ((m.c0 * q.x + m.c1 * q.y) + m.c2 * q.z) + t;
}

}  // namespace csmfrac::simd
