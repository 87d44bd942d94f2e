// Rotation extraction after Müller, Bender, Chentanez & Macklin, "A robust
// method to extract the rotational part of deformations" (MIG 2016), as used
// by the thesis (§4.1, eq. 4.9–4.14).
//
// The rotation R maximizing tr(R^T A) is found by repeatedly rotating the
// current estimate by omega = sum(r_i x a_i) / (|sum(r_i . a_i)| + 1e-9).
// Started from last step's rotation (warm start) it needs one or two
// iterations per sweep; started cold it begins from the quaternion of A.
//
// One change to Müller's update: the step is divided by the exact Hessian
// H = tr(N) I - sym(N), N = A R^T, instead of by tr(N) alone. Müller's step
// shrinks the error only by about a third per update (it converges
// linearly: a 0.05 rad change needs ~12 updates to reach 1e-6), the Newton
// step squares it, so warm starts converge in two or three updates.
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
#pragma once

#include "core/mat3.hpp"
#include "core/sym_eigen3.hpp"

namespace csmfrac {

struct RotationExtraction {
  int iterations = 0;      // rotation updates applied
  bool converged = false;  // |omega| fell below the tolerance
};

template <typename T>
CSM_HD inline RotationExtraction extractRotation(const Mat3<T>& input, Quat<T>& q, int maxIterations,
                                                 T tolerance = T(1e-6)) {
  RotationExtraction result;
  // The rotation does not change when A is scaled, so work on A / |A|:
  // cluster matrices scale with mass * length^2 (1e-12 for a millimetre
  // object in float), and every threshold below is then relative.
  T scale = T(0);
  for (int j = 0; j < 3; ++j)
    scale += std::abs(input.col(j).x) + std::abs(input.col(j).y) + std::abs(input.col(j).z);
  if (!(scale > T(1e-30))) {  // zero (or denormal) matrix: every rotation is optimal
    result.converged = true;
    return result;
  }
  const Mat3<T> a = input * (T(1) / scale);
  const T guard = T(1e-9);
  const T minorEps = T(1e-6);
  int flips = 0;
  for (;;) {
    Mat3<T> r = q.toMatrix();
    Vec3<T> g = cross(r.c0, a.c0) + cross(r.c1, a.c1) + cross(r.c2, a.c2);
    T tr = dot(r.c0, a.c0) + dot(r.c1, a.c1) + dot(r.c2, a.c2);
    // sym(A R^T), the world-frame form of sym(R^T A): same eigenvalues.
    Mat3<T> n = Mat3<T>::zero();
    n.addOuter(a.c0, r.c0);
    n.addOuter(a.c1, r.c1);
    n.addOuter(a.c2, r.c2);
    T s00 = n(0, 0), s11 = n(1, 1), s22 = n(2, 2);
    T s01 = T(0.5) * (n(0, 1) + n(1, 0)), s02 = T(0.5) * (n(0, 2) + n(2, 0)), s12 = T(0.5) * (n(1, 2) + n(2, 1));

    // Newton step: H = tr I - sym(A R^T) is the Hessian of tr(R^T A) in
    // the rotation vector; Müller's step is the same with H ~ tr I. Where H
    // is not positive definite (far from the answer) Müller's step is used.
    Mat3<T> h{{tr - s00, -s01, -s02}, {-s01, tr - s11, -s12}, {-s02, -s12, tr - s22}};
    T minor1 = h(0, 0);
    T minor2 = h(0, 0) * h(1, 1) - s01 * s01;
    T det = h.determinant();
    Vec3<T> omega;
    Mat3<T> hInv;
    if (minor1 > minorEps && minor2 > minorEps * minorEps && det > minorEps * minorEps * minorEps && invert(h, hInv)) {
      omega = hInv * g;
    } else {
      omega = g / (std::abs(tr) + guard);
    }
    T w = norm(omega);
    if (w < tolerance) {
      // Stationary: a maximum unless lambda_max(sym) > tr, a saddle.
      T slack = T(1e-4);
      T bound = std::max(s00 + std::abs(s01) + std::abs(s02),
                         std::max(s11 + std::abs(s01) + std::abs(s12), s22 + std::abs(s02) + std::abs(s12)));
      if (flips < 2 && bound > tr + slack) {
        SymEigen3<T> e = symmetricEigen(Mat3<T>{{s00, s01, s02}, {s01, s11, s12}, {s02, s12, s22}});
        if (e.values.x > tr + slack) {
          q = (Quat<T>::fromAxisAngle(e.maxVector, T(3.14159265358979323846)) * q).normalized();
          ++flips;
          continue;
        }
      }
      result.converged = true;
      return result;
    }
    if (result.iterations >= maxIterations) return result;
    // A Newton step can overshoot far from the answer; a quarter turn per
    // update is plenty and keeps the iteration monotone there.
    const T kMaxStep = T(1.5707963267948966);
    if (w > kMaxStep) {
      omega = omega * (kMaxStep / w);
      w = kMaxStep;
    }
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
