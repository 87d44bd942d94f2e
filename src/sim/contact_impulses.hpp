// The velocity half of collider contact (src/world/contact_stage.cpp):
// sequential impulses over the contacts of each piece, the piece taken as
// a rigid body for them, as rigid-body engines solve contact (Box2D's and
// Jolt's solvers; Catto, "Iterative dynamics with temporal coherence").
//
// The positions are already out of the colliders and shape-matched; what
// is left is the velocity the contact leaves. A velocity made from where a
// vertex ends keeps whatever approach the step had before the surface was
// reached (a vertex 1 cm in at 4.4 m/s keeps 3.8 m/s of it), and a piece
// bounces, slides and stops as a whole: so the impulses act on the piece,
// spread as a rigid motion over all its vertices, which keeps the part of
// the velocity that deforms the piece as it was.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/tet_mesh.hpp"
#include "sim/colliders.hpp"

namespace csmfrac {

// Passes over a piece's contacts (each contact's impulse is clamped as a
// running total, so more passes converge, never overshoot).
inline constexpr int kImpulseIterations = 16;

struct ImpulseScratch {
  std::vector<double> mass;
  std::vector<Vec3d> center, linear, angular;  // per piece: centre of mass; velocity changes
  std::vector<Mat3d> inertia, inverse;
  std::vector<double> normalImpulse;   // per contact: the total so far (>= 0)
  std::vector<float> target;           // per contact: the normal speed it leaves with
};

// For the pieces flagged in `touched` (per piece), with `members` their
// free vertices and `contacts` the vertices the colliders put back this
// step: each contact ends leaving its collider at restitution times its
// approach (when that approach is above kRestitutionSpeed: the stage zeroes
// the approach of a vertex that was touching the step before; else at no
// speed), or faster. Friction is in
// the positions already (src/sim/colliders.cpp). Adds each piece's rigid
// velocity change to its members' velocities.
void solveContactImpulses(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece,
                          const std::vector<uint8_t>& touched, std::span<const uint32_t> members,
                          std::span<const VertexContact> contacts, std::span<const ColliderShape> colliders,
                          std::span<const Vec3d> colliderVelocity, std::vector<Vec3f>& vel, ImpulseScratch& scratch);

}  // namespace csmfrac
