// Mouse picking for the viewer: the ray under a window pixel, the nearest
// surface triangle it hits, and where it meets the drag plane. CPU only.
#pragma once

#include <optional>
#include <span>

#include "csmfrac/tet_mesh.hpp"
#include "render/camera.hpp"

namespace csmfrac::render {

struct Ray {
  Vec3f origin, direction;  // direction: unit
};

// The ray from the eye through pixel (x, y) of a width x height window
// (x to the right, y down, pixel centres at +0.5).
Ray pixelRay(const OrbitCamera& camera, double x, double y, int width, int height);

// Where `point` lands in window pixels (x right, y down); nullopt behind the eye.
std::optional<std::pair<double, double>> projectToPixel(const OrbitCamera& camera, const Vec3f& point, int width,
                                                        int height);

struct SurfaceHit {
  std::size_t triangle = 0;
  float distance = 0.0f;  // along the ray
  Vec3f point;
};

// The nearest triangle of `surface` (positions `pos`) the ray crosses, either side.
std::optional<SurfaceHit> pickSurface(const Ray& ray, std::span<const Vec3f> pos, const BoundarySurface& surface);

// Where the ray meets the plane through `point` with normal `normal`; nullopt
// when it runs parallel to it or the plane is behind the eye.
std::optional<Vec3f> rayPlane(const Ray& ray, const Vec3f& point, const Vec3f& normal);

}  // namespace csmfrac::render
