// Colliders and the contact stage (see the header).
#include "sim/colliders.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "sim/handles.hpp"

namespace csmfrac {

namespace {

// A vertex leaves a collider this many float roundings of its coordinates
// past the surface, so that the float position it is stored at is outside.
constexpr double kSkinUlps = 4.0;
// A vertex pushed out of one collider may end inside another (a wedge
// between two boxes): the colliders are tried again, this many times.
constexpr int kContactPasses = 4;

bool planePenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal) {
  const double side = dot(x - c.point - offset, c.normal);
  if (!(side < 0.0)) return false;
  depth = -side;
  normal = c.normal;
  return true;
}

bool spherePenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal) {
  const Vec3d r = x - c.center - offset;
  const double distance = norm(r);
  if (!(distance < c.radius)) return false;
  depth = c.radius - distance;
  // At the very centre any direction is nearest; up is as good as another.
  normal = distance > 0.0 ? r / distance : Vec3d{0.0, 1.0, 0.0};
  return true;
}

bool boxPenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal) {
  const Vec3d r = x - c.center - offset;
  const Vec3d local{dot(r, c.turn.c0), dot(r, c.turn.c1), dot(r, c.turn.c2)};
  int nearest = 0;
  double gap = -1e300;  // the largest of |local| - half: minus the distance to the nearest face
  for (int a = 0; a < 3; ++a) {
    const double g = std::abs(local[a]) - c.half[a];
    if (g > gap) {
      gap = g;
      nearest = a;
    }
  }
  if (!(gap < 0.0)) return false;
  depth = -gap;
  normal = c.turn.col(nearest) * (local[nearest] < 0.0 ? -1.0 : 1.0);
  return true;
}

double skin(const Vec3d& x) {
  const double scale = std::max({1.0, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  return kSkinUlps * double(FLT_EPSILON) * scale;
}

// Moves x out of every collider it is in (a few passes: out of one may be
// into another); calls hit(collider, depth, normal) for each. True if moved.
template <typename Hit>
bool moveOut(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets, Vec3f& x, Hit&& hit) {
  bool touched = false;
  for (int pass = 0; pass < kContactPasses; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i < colliders.size(); ++i) {
      const Vec3d at = x.cast<double>();
      double depth = 0.0;
      Vec3d n{};
      if (!colliderPenetration(colliders[i], offsets[i], at, depth, n)) continue;
      x = (at + n * (depth + skin(at))).cast<float>();
      hit(i, depth, n);
      moved = touched = true;
    }
    if (!moved) break;
  }
  return touched;
}

}  // namespace

ColliderShape prepareCollider(const ColliderSpec& spec) {
  ColliderShape c;
  c.shape = spec.shape;
  c.friction = spec.friction;
  c.restitution = spec.restitution;
  switch (spec.shape) {
    case ColliderSpec::Shape::Plane:
      c.point = spec.point;
      c.normal = spec.normal / norm(spec.normal);
      break;
    case ColliderSpec::Shape::Box: {
      c.center = (spec.boxMin + spec.boxMax) * 0.5;
      c.half = (spec.boxMax - spec.boxMin) * 0.5;
      const Vec3d axis = spec.rotate.axis / norm(spec.rotate.axis);
      c.turn = Quatd::fromAxisAngle(axis, spec.rotate.degrees * kRadiansPerDegree).toMatrix();
      break;
    }
    case ColliderSpec::Shape::Sphere:
      c.center = spec.center;
      c.radius = spec.radius;
      break;
  }
  return c;
}

bool colliderPenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal) {
  switch (c.shape) {
    case ColliderSpec::Shape::Plane: return planePenetration(c, offset, x, depth, normal);
    case ColliderSpec::Shape::Box: return boxPenetration(c, offset, x, depth, normal);
    case ColliderSpec::Shape::Sphere: return spherePenetration(c, offset, x, depth, normal);
  }
  return false;
}

void colliderOffsets(const std::vector<ColliderSpec>& specs, double t, std::vector<Vec3d>& out) {
  out.resize(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) out[i] = keyframeOffset(specs[i].keyframes, t);
}

void collideVertices(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets,
                     std::span<const Vec3d> velocities, const Vec3d& gravity, const std::vector<uint8_t>& pinned,
                     TetMesh& mesh, ContactStats& stats) {
  stats.contacts.clear();
  stats.deepest = 0.0;
  if (colliders.empty()) return;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (pinned[v] || !mesh.vertexValid[v]) continue;
    VertexContact contact{uint32_t(v), 0, {}, 0.0f};
    const bool touched = moveOut(colliders, offsets, mesh.pos[v], [&](std::size_t i, double depth, const Vec3d& n) {
      stats.deepest = std::max(stats.deepest, depth);
      const double approach = std::max(0.0, -dot(mesh.vel[v].cast<double>() - velocities[i], n));
      // Where it crossed the surface it was slower by what gravity added
      // over the depth: u^2 = v^2 - 2 g_n depth (g_n: gravity into it).
      const double into = std::max(0.0, -dot(gravity, n));
      const double crossing = std::sqrt(std::max(0.0, approach * approach - 2.0 * into * depth));
      contact.collider = uint32_t(i);
      contact.normal = n.cast<float>();
      contact.approach = std::max(contact.approach, float(crossing));
    });
    if (touched) stats.contacts.push_back(contact);
  }
}

void pushOut(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets,
             std::span<const uint32_t> vertices, std::vector<Vec3f>& p) {
  for (uint32_t v : vertices) moveOut(colliders, offsets, p[v], [](std::size_t, double, const Vec3d&) {});
}

}  // namespace csmfrac
