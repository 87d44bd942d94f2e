// The per-cluster kernel shared by the sweeps (thesis eq. 4.4–4.8, 4.18):
// weighted centroid c, Apq = sum w (p - c) q^T, rotation R by warm-started
// extraction, goals g = R q + c (with a modulus, the compliant goals and
// rotation of sim/compliance.hpp: MemberGoals, rotationSource). Also the
// stretch analysis of §4.3 (in analyzeClusters, on the sweeps' result):
// F = Apq Aqq^-1, S = sym(R^T F), largest eigenpair of S.
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/mat3.hpp"
#include "core/rotation_batch.hpp"
#include "core/rotation_extraction.hpp"
#include "core/simd4.hpp"
#include "core/sym_eigen3.hpp"
#include "sim/clusters.hpp"
#include "sim/sweeps.hpp"

namespace csmfrac {

struct ClusterFit {
  Vec3f centroid;
  Mat3f apq;
  Mat3f rotation;
};

inline Quatf loadQuat(const RestQuat& q) { return {q.w, q.x, q.y, q.z}; }
inline RestQuat storeQuat(const Quatf& q) { return {q.w, q.x, q.y, q.z}; }

inline Mat3f loadMat(const std::array<float, 9>& m) {
  return {{m[0], m[1], m[2]}, {m[3], m[4], m[5]}, {m[6], m[7], m[8]}};
}

// Centroid and Apq of cluster c at the working positions p (fit.rotation
// is left for the rotation extraction).
inline void fitMoments(const ClusterSet& cs, uint32_t c, const Vec3f* p, ClusterFit& fit) {
  const uint32_t begin = cs.offsets[c], end = cs.offsets[c + 1];
  const uint32_t* vid = cs.memberVertex.data();
  const float* w = cs.memberWeight.data();
  const Vec3f* q = cs.memberRestOffset.data();

  // One pass: since sum(w q) = 0, Apq = sum w (p - c) q^T = sum w (p - r) q^T
  // for any point r; r = the first member keeps float's precision far from
  // the origin, as c would, without a second pass over the members.
  // (Four-wide vectors, lane for lane the Vec3 arithmetic: see simd4.hpp.)
  using simd::f4;
  const Vec3f r = p[vid[begin]];
  const f4 r4 = simd::load3(r);
  f4 sum = simd::splat(0.0f), a0 = sum, a1 = sum, a2 = sum;
  for (uint32_t s = begin; s < end; ++s) {
    const f4 d = (simd::load3(p[vid[s]]) - r4) * w[s];
    sum += d;
    a0 += d * q[s].x;
    a1 += d * q[s].y;
    a2 += d * q[s].z;
  }
  Vec3f sum3;
  simd::store3(sum3, sum);
  fit.centroid = r + sum3 * cs.invTotalWeight[c];
  simd::store3(fit.apq.c0, a0);
  simd::store3(fit.apq.c1, a1);
  simd::store3(fit.apq.c2, a2);
}

// Rotation of a cluster fitted for the first time: from the quaternion of
// `source` (rotationSource), with up to coldIterations updates; it is warm
// from then on.
[[gnu::noinline]] inline void coldRotation(ClusterSet& cs, uint32_t c, ClusterFit& fit, int coldIterations,
                                           const Mat3f& source) {
  Quatf rot = coldStartRotation(source);
  extractRotation(source, rot, coldIterations);
  cs.rotationWarm[c] = 1;
  cs.rotation[c] = storeQuat(rot);
  fit.rotation = rot.toMatrix();
}

// The matrix whose rotation a fit takes: Apq (thesis eq. 4.7), or, with the
// compliant sweeps' per-cluster metric M (sim/compliance.hpp), Apq M, the
// rotation that their energy's affine part calls for (that of F = Apq Aqq^-1
// where M is not held).
inline Mat3f rotationSource(uint32_t c, const ClusterFit& fit, const RotationMetric* metric) {
  return metric ? fit.apq * loadMat(metric[c]) : fit.apq;
}

// Fits cluster c to the working positions p and updates its warm start;
// with holdRotation (see holdsRotation below), a warm cluster keeps its
// last rotation.
inline ClusterFit fitCluster(ClusterSet& cs, uint32_t c, const Vec3f* p, int warmIterations, int coldIterations,
                             bool holdRotation = false, const RotationMetric* metric = nullptr) {
  ClusterFit fit;
  fitMoments(cs, c, p, fit);
  if (!cs.rotationWarm[c]) {
    coldRotation(cs, c, fit, coldIterations, rotationSource(c, fit, metric));
    return fit;
  }
  if (holdRotation) {
    fit.rotation = loadQuat(cs.rotation[c]).toMatrix();
    return fit;
  }
  Quatf rot = loadQuat(cs.rotation[c]);
  if (metric)
    extractRotation(rotationSource(c, fit, metric), rot, warmIterations);
  else
    extractRotation(fit.apq, rot, warmIterations);
  cs.rotation[c] = storeQuat(rot);
  fit.rotation = rot.toMatrix();
  return fit;
}

// With compliance the sweeps move each cluster only part of the way to its
// goals, so its rotation changes a little in every iteration (on cube_pull
// 80% of the fits take a rotation update, against 4% without): the sweeps
// re-extract it only in every kHeldRotationIterations-th iteration, from
// the first, and fit with the rotation held in between. The rotations still
// converge with the positions; the analysis on the result extracts them
// afresh. (Every 4th: the sweeps cost less than the rigid ones, and the
// 2 m cantilever sags the same to 4 digits as with an update in every
// iteration.)
inline constexpr int kHeldRotationIterations = 4;
inline bool holdsRotation(bool compliant, int iteration) {
  return compliant && iteration % kHeldRotationIterations != 0;
}

// fitCluster for clusters ids[0 .. count), count <= kRotationBatch, with
// the warm rotations extracted side by side (bit-identical to one by one).
inline void fitClusterBatch(ClusterSet& cs, const uint32_t* ids, int count, const Vec3f* p, int warmIterations,
                            int coldIterations, ClusterFit* fits, bool holdRotation = false,
                            const RotationMetric* metric = nullptr) {
  if (holdRotation) {
    for (int i = 0; i < count; ++i)
      fits[i] = fitCluster(cs, ids[i], p, warmIterations, coldIterations, true, metric);
    return;
  }
  Mat3f apq[kRotationBatch];
  Quatf rot[kRotationBatch];
  int lane[kRotationBatch];
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const uint32_t c = ids[i];
    fitMoments(cs, c, p, fits[i]);
    if (!cs.rotationWarm[c]) {
      coldRotation(cs, c, fits[i], coldIterations, rotationSource(c, fits[i], metric));
      continue;
    }
    apq[n] = rotationSource(c, fits[i], metric);
    rot[n] = loadQuat(cs.rotation[c]);
    lane[n++] = i;
  }
  extractRotationBatch(apq, rot, n, warmIterations);
  for (int j = 0; j < n; ++j) {
    cs.rotation[ids[lane[j]]] = storeQuat(rot[j]);
    fits[lane[j]].rotation = rot[j].toMatrix();
  }
}

// The valid clusters of block [8 block, 8 block + 8) into ids, in order;
// returns how many.
inline int validClustersOfBlock(const ClusterSet& cs, int64_t block, uint32_t* ids) {
  int count = 0;
  const int64_t end = std::min(int64_t(cs.size()), (block + 1) * kRotationBatch);
  for (int64_t c = block * kRotationBatch; c < end; ++c)
    if (cs.valid[std::size_t(c)]) ids[count++] = uint32_t(c);
  return count;
}

// Gauss-Seidel's write-back: every free member of cluster c moves to its
// goal R q + c.
inline void writeGoals(const ClusterSet& cs, uint32_t c, const ClusterFit& fit, Vec3f* pos, const uint8_t* pin) {
  const uint32_t* vid = cs.memberVertex.data();
  const Vec3f* q = cs.memberRestOffset.data();
  const simd::Cols r{simd::load3(fit.rotation.c0), simd::load3(fit.rotation.c1), simd::load3(fit.rotation.c2)};
  const simd::f4 t = simd::load3(fit.centroid);
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    const uint32_t v = vid[s];
    if (!pin[v]) simd::store3(pos[v], simd::transform(r, q[s], t));
  }
}

// The goals of cluster c's members: R q + c, or, for the compliant sweeps
// with the shape offsets (sim/compliance.hpp), c + R (q - d) + F d with
// F = Apq Aqq^-1, computed as c + R qr + Apq e from the slots' qr = q - d
// and e = Aqq^-1 d (so that no fit needs F for its goals).
struct MemberGoals {
  simd::Cols r, a;
  simd::f4 t;
  const Vec3f* q;  // q, or qr with the shape offsets
  const Vec3f* e;  // null: R q + c
  MemberGoals(const ClusterSet& cs, const ClusterFit& fit, const ShapeOffsets& shape)
      : r{simd::load3(fit.rotation.c0), simd::load3(fit.rotation.c1), simd::load3(fit.rotation.c2)},
        a{simd::load3(fit.apq.c0), simd::load3(fit.apq.c1), simd::load3(fit.apq.c2)},
        t(simd::load3(fit.centroid)),
        q(shape.rest ? shape.rest : cs.memberRestOffset.data()),
        e(shape.rest ? shape.moment : nullptr) {}
  simd::f4 operator()(uint32_t s) const {
    const simd::f4 g = simd::transform(r, q[s], t);
    return e ? g + simd::transform(a, e[s], simd::splat(0.0f)) : g;
  }
};

// The compliant write-back (sim/compliance.hpp): every free member moves
// dx = -(x - g + beta L) / (h + beta) towards its goal g (MemberGoals with
// the shape offsets), and L += dx; step[s] holds -1 / (h + beta) for the
// Gauss-Seidel sweeps (ClusterCompliance::step).
inline void writeGoalsCompliant(const ClusterSet& cs, uint32_t c, const ClusterFit& fit, Vec3f* pos, const uint8_t* pin,
                                const SweepParams& params) {
  const uint32_t* vid = cs.memberVertex.data();
  const MemberGoals goal(cs, fit, params.shape);
  const simd::f4 b = simd::splat(params.beta[c]);
  const float* step = params.shapeStep;
  Vec3f* lambda = params.lambda;
  for (uint32_t s = cs.offsets[c]; s < cs.offsets[c + 1]; ++s) {
    const uint32_t v = vid[s];
    if (pin[v]) continue;
    const simd::f4 x = simd::load3(pos[v]), l = simd::load3(lambda[s]);
    const simd::f4 dx = ((x - goal(s)) + l * b) * step[s];
    simd::store3(pos[v], x + dx);
    simd::store3(lambda[s], l + dx);
  }
}

// Gauss-Seidel's write-back of cluster c: rigid (the thesis's) or compliant
// (fitted with the rotation metric).
template <bool Compliant>
inline void writeBack(const ClusterSet& cs, uint32_t c, const ClusterFit& fit, Vec3f* pos, const uint8_t* pin,
                      const SweepParams& params) {
  if constexpr (Compliant)
    writeGoalsCompliant(cs, c, fit, pos, pin, params);
  else
    writeGoals(cs, c, fit, pos, pin);
}

// Largest principal stretch and its rest-frame direction (thesis §4.3).
inline void analyzeStretch(ClusterSet& cs, uint32_t c, const ClusterFit& fit) {
  Mat3f f = fit.apq * loadMat(cs.invAqq[c]);
  Mat3f rtf = fit.rotation.transposed() * f;
  SymEigen3<float> eig = symmetricEigen(rtf);
  cs.lambdaMax[c] = eig.values.x;
  cs.crackNormalRest[c] = eig.maxVector;
  cs.stretch[c] = {rtf(0, 0), rtf(1, 1), rtf(2, 2), 0.5f * (rtf(0, 1) + rtf(1, 0)), 0.5f * (rtf(0, 2) + rtf(2, 0)),
                   0.5f * (rtf(1, 2) + rtf(2, 1))};
  cs.centroid[c] = fit.centroid;
}

}  // namespace csmfrac
