// Rotation extraction after Müller, Bender, Chentanez & Macklin, "A robust
// method to extract the rotational part of deformations" (MIG 2016), as used
// by the thesis (§4.1, eq. 4.9–4.14): the rotation R maximizing tr(R^T A) is
// found by repeatedly turning the estimate by a rotation vector omega built
// from sum(r_i x a_i). Started from last step's rotation (warm start) it
// needs one or two updates per sweep; started cold it begins from the
// quaternion of A.
//
// Two changes to Müller's update, both about convergence:
// - Newton scaling. With N = A R^T, the gradient of tr(R^T A) in the
//   rotation vector is g = sum(r_i x a_i) and its Hessian H = tr(N) I -
//   sym(N). Müller divides g by tr(N) alone, which shrinks the error only by
//   about a third per update (linear convergence: a 0.05 rad change needed
//   ~12 updates to reach 1e-6); omega = H^-1 g squares it, so warm starts
//   converge in two or three.
// - Half turns where H is not positive definite. That happens exactly when
//   lambda_max(sym N) >= tr(N), and then turning R by pi about the
//   eigenvector of lambda_max raises tr(R^T A) by 2 (lambda_max - tr N),
//   for any R. It escapes both the 180-degree stall of the plain iteration
//   (every r_i x a_i vanishes) and the far region where Müller's step
//   swings between two states for ever (seen for inverted clusters).
// Long steps (> 0.25 rad) are halved until tr(R^T A) does not drop.
#pragma once

#include "core/mat3.hpp"
#include "core/sym_eigen3.hpp"

namespace csmfrac {

struct RotationExtraction {
  int iterations = 0;      // rotation updates applied
  // |omega| was seen below the tolerance. An extraction that spends all of
  // maxIterations returns at once after its last update, without the
  // evaluation that would tell, so it reports false then.
  bool converged = false;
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
  const T slack = T(1e-4);
  const T kHalfTurn = T(3.14159265358979323846);
  const T kMaxStep = T(1.5707963267948966);
  int halfTurns = 0;
  for (;;) {
    Mat3<T> r = q.toMatrix();
    Vec3<T> g = cross(r.c0, a.c0) + cross(r.c1, a.c1) + cross(r.c2, a.c2);
    T tr = dot(r.c0, a.c0) + dot(r.c1, a.c1) + dot(r.c2, a.c2);
    Mat3<T> n = Mat3<T>::zero();
    n.addOuter(a.c0, r.c0);
    n.addOuter(a.c1, r.c1);
    n.addOuter(a.c2, r.c2);
    T s00 = n(0, 0), s11 = n(1, 1), s22 = n(2, 2);
    T s01 = T(0.5) * (n(0, 1) + n(1, 0)), s02 = T(0.5) * (n(0, 2) + n(2, 0)), s12 = T(0.5) * (n(1, 2) + n(2, 1));
    // Converged already? |omega| = |H^-1 g| <= |g| / lambda_min(H), and
    // Gershgorin bounds lambda_min(H) from below: where that bound proves
    // |omega| < tolerance the solve is skipped (most sweeps of a step end here).
    {
      const T a01 = std::abs(s01), a02 = std::abs(s02), a12 = std::abs(s12);
      T lower = tr - s00 - a01 - a02;
      lower = std::min(lower, tr - s11 - a01 - a12);
      lower = std::min(lower, tr - s22 - a02 - a12);
      if (lower > minorEps && dot(g, g) < tolerance * tolerance * lower * lower) {
        result.converged = true;
        return result;
      }
    }
    Mat3<T> h{{tr - s00, -s01, -s02}, {-s01, tr - s11, -s12}, {-s02, -s12, tr - s22}};
    Mat3<T> hInv;
    const bool positive = h(0, 0) > minorEps && h(0, 0) * h(1, 1) - s01 * s01 > minorEps * minorEps &&
                          h.determinant() > minorEps * minorEps * minorEps && invert(h, hInv);

    if (!positive && halfTurns < 4) {
      SymEigen3<T> e = symmetricEigen(Mat3<T>{{s00, s01, s02}, {s01, s11, s12}, {s02, s12, s22}});
      if (e.values.x > tr + slack) {
        if (result.iterations >= maxIterations) return result;
        q = (Quat<T>::fromAxisAngle(e.maxVector, kHalfTurn) * q).normalized();
        ++halfTurns;
        ++result.iterations;
        continue;
      }
    }

    Vec3<T> omega = positive ? hInv * g : g / (std::abs(tr) + guard);
    T w = norm(omega);
    if (w < tolerance) {
      result.converged = true;
      return result;
    }
    if (result.iterations >= maxIterations) return result;
    if (positive && w <= T(0.25)) {
      // A short Newton step: turn by the unit quaternion along (1, omega / 2),
      // an angle of 2 atan(|omega| / 2) = |omega| (1 - |omega|^2 / 12 ...), so
      // convergence stays quadratic, without a sine or a cosine.
      const Vec3<T> v = omega * T(0.5);
      q = (Quat<T>{T(1), v.x, v.y, v.z} * q).normalized();
      if (++result.iterations >= maxIterations) return result;  // no evaluation that nobody reads
      continue;
    }
    Vec3<T> axis = omega / w;
    w = w > kMaxStep ? kMaxStep : w;
    Quat<T> next = (Quat<T>::fromAxisAngle(axis, w) * q).normalized();
    {
      for (int halving = 0; halving < 12; ++halving) {
        Mat3<T> rn = next.toMatrix();
        if (dot(rn.c0, a.c0) + dot(rn.c1, a.c1) + dot(rn.c2, a.c2) >= tr) break;
        w *= T(0.5);
        next = (Quat<T>::fromAxisAngle(axis, w) * q).normalized();
      }
    }
    q = next;
    if (++result.iterations >= maxIterations) return result;
  }
}

// Cold start: begin from the quaternion of A itself.
template <typename T>
CSM_HD inline Quat<T> coldStartRotation(const Mat3<T>& a) {
  return Quat<T>::fromMatrix(a);
}

}  // namespace csmfrac
