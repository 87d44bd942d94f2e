// What the contact tests share: a floor, and the heights of a world's
// valid vertices.
#pragma once

#include <algorithm>

#include "csmfrac/world.hpp"

namespace csmfrac::test {

inline ColliderSpec floorPlane(double restitution = 0.0, double friction = 0.5) {
  ColliderSpec c;
  c.name = "floor";
  c.shape = ColliderSpec::Shape::Plane;
  c.restitution = restitution;
  c.friction = friction;
  return c;
}

inline double lowestY(const World& w) {
  double y = 1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) y = std::min(y, double(w.positions()[v].y));
  return y;
}

inline double highestY(const World& w) {
  double y = -1e300;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) y = std::max(y, double(w.positions()[v].y));
  return y;
}

}  // namespace csmfrac::test
