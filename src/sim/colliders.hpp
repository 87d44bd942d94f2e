// Colliders (scene "colliders", docs/contact.md): rigid obstacles placed
// in the world, and the contact stage that puts the vertices that ended a
// step inside one, or whose path of the step went through one, back on its
// surface.
//
// Why after the integration, per vertex: a step moves every free vertex
// by x += dt v after the sweeps, so a test made anywhere before that
// could still leave a vertex inside. Projecting the final positions makes
// "no vertex ends a step inside a collider" hold by construction, and the
// next step's sweeps see the projected positions as where the material
// is, so the correction spreads through the body as the shape matching
// spreads a handle's. The velocity change at the contact is an impulse
// along the normal that only removes approach (never pulls), with
// Coulomb friction bounded by it, so contact cannot add energy beyond
// what lifting a vertex by its penetration depth does (docs/contact.md
// measures it).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/settings.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Below this approach speed a contact keeps no bounce (Box2D's and Jolt's
// restitution threshold): a vertex resting on a floor approaches it at
// g dt every step, and bouncing that back would keep it jittering.
inline constexpr double kRestitutionSpeed = 1.0;  // m/s

// A ColliderSpec prepared for the per-vertex test.
struct ColliderShape {
  ColliderSpec::Shape shape = ColliderSpec::Shape::Plane;
  Vec3d point{}, normal{0.0, 1.0, 0.0};  // plane (unit normal)
  Vec3d center{};                        // box and sphere, before any offset
  Vec3d half{};                          // box: half extents along its own axes
  Mat3d turn = Mat3d::identity();        // box: its axes in the world (columns)
  double radius = 0.0;                   // sphere
  double friction = 0.0, restitution = 0.0;
};
ColliderShape prepareCollider(const ColliderSpec& spec);

// How deep `x` is inside collider `c` moved by `offset` (strictly inside:
// depth > 0), and the unit normal of the surface point it leaves by,
// pointing out: the nearest, or for a box, when `from` (where the vertex
// was, relative to the collider's offset then) is outside it, the face it
// came in through; and with `from`, also an x outside whose straight path
// from `from` went through a box or a sphere (deeper than a quarter of its
// thinnest half size): then the depth behind the plane of the face it
// entered by (a sphere's tangent plane where the path met it). False
// otherwise.
bool colliderPenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal,
                         const Vec3d* from = nullptr);

// Whether x is within `margin` of collider c moved by `offset`, or inside
// it (a bounding test: a box's is its box grown by the margin).
bool colliderNear(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double margin);

// Where each collider is at time t: its keyframes' offset.
void colliderOffsets(const std::vector<ColliderSpec>& specs, double t, std::vector<Vec3d>& out);

// One vertex a collider put back this step.
struct VertexContact {
  uint32_t vertex = 0;
  uint32_t collider = 0;  // the last collider it was found inside
  Vec3f normal{};         // that collider's outward normal where it was put back
  // How fast it was moving into the collider where it crossed the surface
  // (its approach at the end of the step, less what gravity added over the
  // depth it went in), m/s; 0 for a vertex that was already touching one
  // the step before (no impact: src/world/contact_stage.cpp).
  float approach = 0.0f;
};

struct ContactStats {
  std::vector<VertexContact> contacts;  // ascending vertex
};

// The contact stage's first part. `offsets` are the colliders' at the end
// of the step, `then` at its start, `velocities` over it; `start` where
// each vertex was at its start. Every valid vertex not pinned that is
// inside a collider, or whose path from `start` went through one (see
// colliderPenetration), moves out (a float rounding past the surface); its
// velocity is left as it is (the stage makes the velocities from where the
// vertices end).
void collideVertices(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets,
                     std::span<const Vec3d> then, std::span<const Vec3d> velocities, const Vec3d& gravity,
                     const std::vector<uint8_t>& pinned, std::span<const Vec3f> start, TetMesh& mesh,
                     ContactStats& stats);

// Positions only: every listed vertex inside a collider moves out (the
// iterations of the contact solve). With `paths`, `start` is where each
// vertex began the step: a box is left by the face it came in by, and a
// vertex whose path went through a collider moves out too. Without (a
// start guessed from a velocity the contact impulses may have turned
// round), a vertex inside leaves by the nearest face and paths are not
// tested.
void pushOut(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets, std::span<const Vec3d> then,
             std::span<const uint32_t> vertices, std::span<const Vec3f> start, std::vector<Vec3f>& p, bool paths);

}  // namespace csmfrac
