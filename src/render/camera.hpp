// An orbit camera: it looks at `target` from `distance` away, turned
// `azimuth` degrees about the vertical (y) axis and raised `elevation`
// degrees above the horizontal. Perspective projection.
#pragma once

#include <Eigen/Core>
#include <span>

#include "csmfrac/vec3.hpp"

namespace csmfrac::render {

struct OrbitCamera {
  Vec3f target{0, 0, 0};
  float azimuth = 35.0f;    // degrees
  float elevation = 22.0f;  // degrees
  float distance = 3.0f;
  float fovY = 35.0f;       // degrees
  // Where the target appears across the image, in normalized device x (-1
  // left edge, 0 middle, 1 right edge): a lens shift that leaves room for
  // a panel at one side without turning the view.
  float centerX = 0.0f;

  Vec3f eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
};

// A camera that frames the points (their bounding sphere) with some room.
OrbitCamera frameBounds(std::span<const Vec3f> points);

}  // namespace csmfrac::render
