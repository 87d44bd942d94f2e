// Warm-started rotation extraction for up to eight clusters at once.
//
// extractRotation (rotation_extraction.hpp) spends most of its time on one
// path: a warm start that is either converged already or takes one or two
// short Newton steps. That path runs here with one cluster per lane of an
// eight-float vector; every lane does exactly the operations of the scalar
// code, in the same order, so each result is bit-identical to
// extractRotation's. A lane that leaves the path (H not positive definite,
// or a step longer than 0.25 rad) is redone by the scalar code from its
// original rotation.
//
// Built twice, for AVX2 and for plain x86-64 (both without FMA, which
// would change the rounding); the loader picks the one the CPU runs.
#pragma once

#include "core/mat3.hpp"

namespace csmfrac {

inline constexpr int kRotationBatch = 8;

// q[i] is updated in place from a[i] for i < count (count <= kRotationBatch),
// as extractRotation(a[i], q[i], maxIterations) would. Returns the lanes
// (bit i for lane i) that the scalar code redid.
int extractRotationBatch(const Mat3f* a, Quatf* q, int count, int maxIterations);

}  // namespace csmfrac
