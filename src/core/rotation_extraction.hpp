// Rotation extraction after Müller, Bender, Chentanez & Macklin, "A robust
// method to extract the rotational part of deformations" (MIG 2016), as used
// by the thesis (§4.1, eq. 4.9–4.14).
//
// The rotation R maximizing tr(R^T A) is found by repeatedly rotating the
// current estimate by omega = sum(r_i x a_i) / (|sum(r_i . a_i)| + 1e-9).
// Started from last step's rotation (warm start) it needs one or two
// iterations per sweep; started cold it begins from the quaternion of A.
//
// The plain iteration stalls when the estimate is exactly 180 degrees away
// from the answer (every r_i x a_i vanishes). At such a stationary point
// M = R^T A is symmetric and r_j.a_j + r_k.a_k < 0 for some pair; turning
// R half way round axis i then raises tr(R^T A), so we do that and go on.
#pragma once

#include "core/mat3.hpp"

namespace csmfrac {

struct RotationExtraction {
  int iterations = 0;      // rotation updates applied
  bool converged = false;  // |omega| fell below the tolerance
};

template <typename T>
CSM_HD inline RotationExtraction extractRotation(const Mat3<T>& a, Quat<T>& q, int maxIterations,
                                                 T tolerance = T(1e-6)) {
  RotationExtraction result;
  int flips = 0;
  for (;;) {
    Mat3<T> r = q.toMatrix();
    T d0 = dot(r.c0, a.c0), d1 = dot(r.c1, a.c1), d2 = dot(r.c2, a.c2);
    Vec3<T> omega = (cross(r.c0, a.c0) + cross(r.c1, a.c1) + cross(r.c2, a.c2)) /
                    (std::abs(d0 + d1 + d2) + T(1e-9));
    T w = norm(omega);
    if (w < tolerance) {
      // Stationary: a maximum unless a half turn about some axis does better.
      T pair[3] = {d1 + d2, d0 + d2, d0 + d1};
      int axis = 0;
      for (int i = 1; i < 3; ++i)
        if (pair[i] < pair[axis]) axis = i;
      T scale = std::abs(d0) + std::abs(d1) + std::abs(d2);
      if (pair[axis] < -T(1e-4) * scale && flips < 2) {
        Vec3<T> local{};
        local[axis] = T(1);
        q = (q * Quat<T>::fromAxisAngle(local, T(3.14159265358979323846))).normalized();
        ++flips;
        continue;
      }
      result.converged = true;
      return result;
    }
    if (result.iterations >= maxIterations) return result;
    q = (Quat<T>::fromAxisAngle(omega / w, w) * q).normalized();
    ++result.iterations;
  }
}

// Cold start: begin from the quaternion of A itself.
template <typename T>
CSM_HD inline Quat<T> coldStartRotation(const Mat3<T>& a) {
  return Quat<T>::fromMatrix(a);
}

}  // namespace csmfrac
