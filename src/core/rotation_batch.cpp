// Eight-lane form of extractRotation's warm path; see rotation_batch.hpp.
// Each expression below names the scalar line it mirrors: the operands and
// their order must stay the same for the lanes to stay bit-identical.
#include "core/rotation_batch.hpp"

#include "core/rotation_extraction.hpp"

namespace csmfrac {
namespace {

using f8 = float __attribute__((vector_size(32)));
using m8 = int __attribute__((vector_size(32)));  // lane masks: 0 or -1

struct V {
  f8 x, y, z;
};
struct M {
  V c0, c1, c2;  // columns, as Mat3
};

inline f8 splat(float s) { return f8{} + s; }
inline V add(const V& a, const V& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V scale(const V& a, f8 s) { return {a.x * s, a.y * s, a.z * s}; }
inline f8 dot(const V& a, const V& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V cross(const V& a, const V& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline f8 absv(f8 v) { return (f8)((m8)v & 0x7fffffff); }  // std::abs: clears the sign bit
inline f8 minv(f8 a, f8 b) { return b < a ? b : a; }      // std::min(a, b)
inline f8 sqrtv(f8 v) {
  f8 r;
  for (int i = 0; i < kRotationBatch; ++i) r[i] = __builtin_sqrtf(v[i]);  // becomes one vsqrtps
  return r;
}
inline bool any(m8 m) {
  int acc = 0;
  for (int i = 0; i < kRotationBatch; ++i) acc |= m[i];
  return acc != 0;
}

struct Q {
  f8 w, x, y, z;
};

// Quat::toMatrix
inline M toMatrix(const Q& q) {
  const f8 xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z, xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z,
           wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  const f8 one = splat(1.0f), two = splat(2.0f);
  return {{one - two * (yy + zz), two * (xy + wz), two * (xz - wy)},
          {two * (xy - wz), one - two * (xx + zz), two * (yz + wx)},
          {two * (xz + wy), two * (yz - wx), one - two * (xx + yy)}};
}

// Quat{1, v} * q, then Quat::normalized
inline Q shortStep(const V& v, const Q& b) {
  const f8 one = splat(1.0f);
  Q p{one * b.w - v.x * b.x - v.y * b.y - v.z * b.z, one * b.x + v.x * b.w + v.y * b.z - v.z * b.y,
      one * b.y - v.x * b.z + v.y * b.w + v.z * b.x, one * b.z + v.x * b.y - v.y * b.x + v.z * b.w};
  const f8 n = sqrtv(p.w * p.w + p.x * p.x + p.y * p.y + p.z * p.z);
  const m8 pos = n > 0.0f;
  return {pos ? p.w / n : one, pos ? p.x / n : f8{}, pos ? p.y / n : f8{}, pos ? p.z / n : f8{}};
}

// The eight lanes of the warm path. Returns the lanes that left it.
__attribute__((target_clones("avx2", "default"))) int warmPath(const Mat3f* in, Quatf* out, int count,
                                                                 int maxIterations) {
  V ac0, ac1, ac2;
  Q q;
  for (int i = 0; i < kRotationBatch; ++i) {
    const Mat3f& m = in[i < count ? i : 0];
    const Quatf& r = out[i < count ? i : 0];
    ac0.x[i] = m.c0.x, ac0.y[i] = m.c0.y, ac0.z[i] = m.c0.z;
    ac1.x[i] = m.c1.x, ac1.y[i] = m.c1.y, ac1.z[i] = m.c1.z;
    ac2.x[i] = m.c2.x, ac2.y[i] = m.c2.y, ac2.z[i] = m.c2.z;
    q.w[i] = r.w, q.x[i] = r.x, q.y[i] = r.y, q.z[i] = r.z;
  }
  // scale += |x| + |y| + |z| per column, from 0
  f8 sc = f8{};
  sc += absv(ac0.x) + absv(ac0.y) + absv(ac0.z);
  sc += absv(ac1.x) + absv(ac1.y) + absv(ac1.z);
  sc += absv(ac2.x) + absv(ac2.y) + absv(ac2.z);
  m8 active = sc > 1e-30f;  // a zero matrix is converged as it is
  for (int i = count; i < kRotationBatch; ++i) active[i] = 0;
  const f8 inv = splat(1.0f) / sc;
  const M a{scale(ac0, inv), scale(ac1, inv), scale(ac2, inv)};

  const float tolerance = 1e-6f, minorEps = 1e-6f;
  m8 fallback = m8{};
  for (int k = 0; k < maxIterations && any(active); ++k) {
    const M r = toMatrix(q);
    const V g = add(add(cross(r.c0, a.c0), cross(r.c1, a.c1)), cross(r.c2, a.c2));
    const f8 tr = dot(r.c0, a.c0) + dot(r.c1, a.c1) + dot(r.c2, a.c2);
    // n = 0; n.addOuter(a.cj, r.cj) for j = 0, 1, 2
    const f8 z = f8{};
    const V n0{((z + a.c0.x * r.c0.x) + a.c1.x * r.c1.x) + a.c2.x * r.c2.x,
               ((z + a.c0.y * r.c0.x) + a.c1.y * r.c1.x) + a.c2.y * r.c2.x,
               ((z + a.c0.z * r.c0.x) + a.c1.z * r.c1.x) + a.c2.z * r.c2.x};
    const V n1{((z + a.c0.x * r.c0.y) + a.c1.x * r.c1.y) + a.c2.x * r.c2.y,
               ((z + a.c0.y * r.c0.y) + a.c1.y * r.c1.y) + a.c2.y * r.c2.y,
               ((z + a.c0.z * r.c0.y) + a.c1.z * r.c1.y) + a.c2.z * r.c2.y};
    const V n2{((z + a.c0.x * r.c0.z) + a.c1.x * r.c1.z) + a.c2.x * r.c2.z,
               ((z + a.c0.y * r.c0.z) + a.c1.y * r.c1.z) + a.c2.y * r.c2.z,
               ((z + a.c0.z * r.c0.z) + a.c1.z * r.c1.z) + a.c2.z * r.c2.z};
    const f8 s00 = n0.x, s11 = n1.y, s22 = n2.z;
    const f8 s01 = 0.5f * (n1.x + n0.y), s02 = 0.5f * (n2.x + n0.z), s12 = 0.5f * (n2.y + n1.z);
    // Gershgorin: converged without a solve
    const f8 a01 = absv(s01), a02 = absv(s02), a12 = absv(s12);
    f8 lower = tr - s00 - a01 - a02;
    lower = minv(lower, tr - s11 - a01 - a12);
    lower = minv(lower, tr - s22 - a02 - a12);
    const m8 settled = (lower > minorEps) & (dot(g, g) < tolerance * tolerance * lower * lower);
    // h, its positivity and invert(h, hInv)
    const V h0{tr - s00, -s01, -s02}, h1{-s01, tr - s11, -s12}, h2{-s02, -s12, tr - s22};
    const V r0 = cross(h1, h2), r1 = cross(h2, h0), r2 = cross(h0, h1);
    const f8 det = dot(h0, r0);
    const f8 hs = sqrtv(dot(h0, h0)) * sqrtv(dot(h1, h1)) * sqrtv(dot(h2, h2));
    const m8 invertible = (absv(det) > 1e-12f * hs) & (hs != 0.0f);
    const m8 positive = (h0.x > minorEps) & (h0.x * h1.y - s01 * s01 > minorEps * minorEps) &
                        (dot(h0, cross(h1, h2)) > minorEps * minorEps * minorEps) & invertible;
    const f8 id = 1.0f / det;
    // hInv = (rows r0, r1, r2) / det; omega = hInv * g
    const V hi0{r0.x * id, r1.x * id, r2.x * id}, hi1{r0.y * id, r1.y * id, r2.y * id},
        hi2{r0.z * id, r1.z * id, r2.z * id};
    const V omega = add(add(scale(hi0, g.x), scale(hi1, g.y)), scale(hi2, g.z));
    const f8 w = sqrtv(dot(omega, omega));

    const m8 open = active & ~settled;
    fallback |= open & ~(positive & ((w < tolerance) | (w <= 0.25f)));
    const m8 step = open & positive & ~(w < tolerance) & (w <= 0.25f);
    const Q next = shortStep(scale(omega, splat(0.5f)), q);
    q = {step ? next.w : q.w, step ? next.x : q.x, step ? next.y : q.y, step ? next.z : q.z};
    active = step;  // the others are settled, converged or left the path
  }
  int left = 0;
  for (int i = 0; i < count; ++i) {
    if (fallback[i]) {
      left |= 1 << i;
      continue;
    }
    out[i] = {q.w[i], q.x[i], q.y[i], q.z[i]};
  }
  return left;
}

}  // namespace

int extractRotationBatch(const Mat3f* a, Quatf* q, int count, int maxIterations) {
  if (count <= 0) return 0;
  if (maxIterations < 1) {  // extractRotation's evaluation-only case: rare, keep it scalar
    for (int i = 0; i < count; ++i) extractRotation(a[i], q[i], maxIterations);
    return (1 << count) - 1;
  }
  const int left = warmPath(a, q, count, maxIterations);
  for (int i = 0; i < count; ++i)
    if (left & (1 << i)) extractRotation(a[i], q[i], maxIterations);
  return left;
}

}  // namespace csmfrac
