#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace csmfrac::render {

namespace {
constexpr float kDegree = 3.14159265358979f / 180.0f;
}

Vec3f OrbitCamera::eye() const {
  const float a = azimuth * kDegree, e = elevation * kDegree;
  return target + Vec3f{std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)} * distance;
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Vec3f e = eye();
  const Eigen::Vector3f eyeV(e.x, e.y, e.z), at(target.x, target.y, target.z);
  const Eigen::Vector3f f = (at - eyeV).normalized();
  // Right is along the orbit's azimuth (never parallel to f, so no roll
  // near the poles); up completes the frame.
  const float a = azimuth * kDegree;
  const Eigen::Vector3f s(std::cos(a), 0.0f, -std::sin(a));
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eyeV);
  m(1, 3) = -u.dot(eyeV);
  m(2, 3) = f.dot(eyeV);
  return m;
}

Eigen::Matrix4f OrbitCamera::projection(float aspect) const {
  const float nearZ = std::max(1e-4f, 0.02f * distance), farZ = 50.0f * distance;
  const float t = 1.0f / std::tan(0.5f * fovY * kDegree);
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = t / aspect;
  p(0, 2) = -centerX;  // x_clip += centerX * w_clip (w_clip = -z_view): the target lands at centerX
  p(1, 1) = t;
  p(2, 2) = (farZ + nearZ) / (nearZ - farZ);
  p(2, 3) = 2.0f * farZ * nearZ / (nearZ - farZ);
  p(3, 2) = -1.0f;
  return p;
}

OrbitCamera frameBounds(std::span<const Vec3f> points) {
  OrbitCamera camera;
  if (points.empty()) return camera;
  Vec3f lo = points[0], hi = points[0];
  for (const Vec3f& p : points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  camera.target = (lo + hi) * 0.5f;
  const float radius = std::max(0.5f * norm(hi - lo), 1e-6f);
  // The sphere fills about 60% of the height: room for what moves.
  camera.distance = radius / std::sin(0.5f * camera.fovY * kDegree) / 0.6f;
  return camera;
}

}  // namespace csmfrac::render
