// Colliders as the renderer and the viewer draw them: boxes and spheres as
// shaded solids where their keyframes have them at a time, a plane that is
// not the floor as a square around the point nearest the view's target
// (the floor plane is where the ground grid is drawn).
#pragma once

#include <vector>

#include "csmfrac/settings.hpp"
#include "render/palette.hpp"
#include "render/surface_vertices.hpp"

namespace csmfrac::render {

inline constexpr Rgb kColliderColor{0.42f, 0.44f, 0.48f};

// A plane whose normal is this close to +y (cosine) is a floor: the grid
// marks it instead of a square.
inline constexpr float kFloorCosine = 0.999f;

// Appends the triangles of `colliders` at time `seconds`; a plane that is
// no floor becomes a square of half width `extent` around the point of it
// nearest `target`.
void appendColliderTriangles(const std::vector<ColliderSpec>& colliders, double seconds, const Vec3f& target,
                             float extent, std::vector<DrawVertex>& out);

// The height of the highest floor plane among `colliders`, if any.
bool floorHeight(const std::vector<ColliderSpec>& colliders, float& y);

}  // namespace csmfrac::render
