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
// from the answer (every r_i x a_i vanishes), and it can settle on such a
// saddle from other starts too. At a stationary point M = R^T A is
// symmetric, and R is the maximum only if lambda_j + lambda_k >= 0 for every
// pair of eigenvalues of M, i.e. lambda_max(M) <= tr(M). Otherwise a half
// turn about the eigenvector of lambda_max raises tr(R^T A) by
// 2 (lambda_max - tr M) and lands on the maximum, so we do that and go on.
// (Checking only the coordinate pairs r_j.a_j + r_k.a_k misses saddles whose
// eigenvectors are not the axes of R.) A Gershgorin bound settles the usual
// case without the eigen solve.
//
// The guard against a zero denominator is relative to the size of A: cluster
// matrices scale with mass * length^2 (~1e-12 for a millimetre object), and
// an absolute 1e-9 would shrink every step there.
#pragma once

#include "core/mat3.hpp"
#include "core/sym_eigen3.hpp"

namespace csmfrac {

struct RotationExtraction {
  int iterations = 0;      // rotation updates applied
  bool converged = false;  // |omega| fell below the tolerance
};

template <typename T>
CSM_HD inline RotationExtraction extractRotation(const Mat3<T>& a, Quat<T>& q, int maxIterations,
                                                 T tolerance = T(1e-6)) {
  RotationExtraction result;
  T scale = T(0);
  for (int j = 0; j < 3; ++j) scale += std::abs(a.col(j).x) + std::abs(a.col(j).y) + std::abs(a.col(j).z);
  const T guard = T(1e-9) * scale + T(1e-30);
  int flips = 0;
  for (;;) {
    Mat3<T> r = q.toMatrix();
    T d0 = dot(r.c0, a.c0), d1 = dot(r.c1, a.c1), d2 = dot(r.c2, a.c2);
    Vec3<T> omega = (cross(r.c0, a.c0) + cross(r.c1, a.c1) + cross(r.c2, a.c2)) / (std::abs(d0 + d1 + d2) + guard);
    T w = norm(omega);
    if (w < tolerance) {
      // Stationary: a maximum unless lambda_max(sym(R^T A)) > tr(R^T A).
      T tr = d0 + d1 + d2;
      T slack = T(1e-4) * scale;
      T m01 = T(0.5) * (dot(r.c0, a.c1) + dot(r.c1, a.c0));
      T m02 = T(0.5) * (dot(r.c0, a.c2) + dot(r.c2, a.c0));
      T m12 = T(0.5) * (dot(r.c1, a.c2) + dot(r.c2, a.c1));
      T bound = std::max(d0 + std::abs(m01) + std::abs(m02),
                         std::max(d1 + std::abs(m01) + std::abs(m12), d2 + std::abs(m02) + std::abs(m12)));
      if (flips < 2 && bound > tr + slack) {
        SymEigen3<T> e = symmetricEigen(Mat3<T>{{d0, m01, m02}, {m01, d1, m12}, {m02, m12, d2}});
        if (e.values.x > tr + slack) {
          q = (q * Quat<T>::fromAxisAngle(e.maxVector, T(3.14159265358979323846))).normalized();
          ++flips;
          continue;
        }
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
