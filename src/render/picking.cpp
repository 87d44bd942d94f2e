#include "render/picking.hpp"

#include <Eigen/LU>

#include <cmath>

namespace csmfrac::render {

Ray pixelRay(const OrbitCamera& camera, double x, double y, int width, int height) {
  const float aspect = float(width) / float(std::max(height, 1));
  const Eigen::Matrix4f inverse = (camera.projection(aspect) * camera.view()).inverse();
  const float nx = float(2.0 * x / width - 1.0), ny = float(1.0 - 2.0 * y / height);
  Eigen::Vector4f nearPoint = inverse * Eigen::Vector4f(nx, ny, -1.0f, 1.0f);
  Eigen::Vector4f farPoint = inverse * Eigen::Vector4f(nx, ny, 1.0f, 1.0f);
  nearPoint /= nearPoint.w();
  farPoint /= farPoint.w();
  const Vec3f a{nearPoint.x(), nearPoint.y(), nearPoint.z()}, b{farPoint.x(), farPoint.y(), farPoint.z()};
  return {camera.eye(), normalized(b - a)};
}

std::optional<std::pair<double, double>> projectToPixel(const OrbitCamera& camera, const Vec3f& point, int width,
                                                        int height) {
  const float aspect = float(width) / float(std::max(height, 1));
  const Eigen::Vector4f clip = camera.projection(aspect) * camera.view() * Eigen::Vector4f(point.x, point.y, point.z, 1.0f);
  if (!(clip.w() > 0.0f)) return std::nullopt;
  const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  return std::make_pair((nx + 1.0) * 0.5 * width, (1.0 - ny) * 0.5 * height);
}

std::optional<SurfaceHit> pickSurface(const Ray& ray, std::span<const Vec3f> pos, const BoundarySurface& surface) {
  std::optional<SurfaceHit> best;
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    // Moller-Trumbore, both faces.
    const Tri& t = surface.triangles[i];
    const Vec3f e1 = pos[t[1]] - pos[t[0]], e2 = pos[t[2]] - pos[t[0]];
    const Vec3f p = cross(ray.direction, e2);
    const float det = dot(e1, p);
    if (std::abs(det) < 1e-12f) continue;
    const float inv = 1.0f / det;
    const Vec3f s = ray.origin - pos[t[0]];
    const float u = dot(s, p) * inv;
    if (u < 0.0f || u > 1.0f) continue;
    const Vec3f q = cross(s, e1);
    const float v = dot(ray.direction, q) * inv;
    if (v < 0.0f || u + v > 1.0f) continue;
    const float d = dot(e2, q) * inv;
    if (d <= 0.0f || (best && d >= best->distance)) continue;
    best = SurfaceHit{i, d, ray.origin + ray.direction * d};
  }
  return best;
}

std::optional<Vec3f> rayPlane(const Ray& ray, const Vec3f& point, const Vec3f& normal) {
  const float denom = dot(ray.direction, normal);
  if (std::abs(denom) < 1e-9f) return std::nullopt;
  const float d = dot(point - ray.origin, normal) / denom;
  if (!(d > 0.0f)) return std::nullopt;
  return ray.origin + ray.direction * d;
}

}  // namespace csmfrac::render
