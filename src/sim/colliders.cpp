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
// A path that went deeper into a collider than this share of its thinnest
// half size (a sphere's radius) went through it; a vertex sliding over one
// dips less (spherePenetration, pathGoesThroughBox).
constexpr double kThroughShare = 0.25;

bool planePenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal) {
  const double side = dot(x - c.point - offset, c.normal);
  if (!(side < 0.0)) return false;
  depth = -side;
  normal = c.normal;
  return true;
}

// Inside the sphere; or, when the vertex came from outside (`from`, where it
// was relative to the sphere then), a path that went through it within the
// step (a sphere smaller than the step): in by the point where the path
// met it, the end pulled back onto the tangent plane there. Through means
// deeper than a quarter of the radius (kThroughShare): a vertex sliding
// over the ball cuts a chord a hair under its surface every step (a step
// of s along it dips s^2 / 8r), and is not caught.
bool spherePenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, const Vec3d* from, double& depth,
                       Vec3d& normal) {
  const Vec3d r = x - c.center - offset;
  const double distance = norm(r);
  if (distance < c.radius) {
    depth = c.radius - distance;
    // At the very centre any direction is nearest; up is as good as another.
    normal = distance > 0.0 ? r / distance : Vec3d{0.0, 1.0, 0.0};
    return true;
  }
  if (!from) return false;
  // |f + s d| = radius for s in (0, 1), f outside: the first meeting.
  const Vec3d f = *from - c.center, d = r - f;
  const double a = dot(d, d), b = dot(f, d), k = dot(f, f) - c.radius * c.radius;
  if (!(k >= 0.0) || !(b < 0.0) || !(a > 0.0)) return false;  // started inside, or not coming closer
  const double disc = b * b - a * k;
  if (!(disc > 0.0)) return false;
  const double s = (-b - std::sqrt(disc)) / a;
  if (!(s >= 0.0 && s < 1.0)) return false;
  const double nearest = std::clamp(-b / a, 0.0, 1.0);  // the path's point nearest the centre
  if (!(norm(f + d * nearest) < (1.0 - kThroughShare) * c.radius)) return false;
  const Vec3d meet = f + d * s;
  normal = meet / c.radius;
  depth = dot(meet - r, normal);
  return depth > 0.0;
}

// How deep inside a box of half sizes `half` the point `p` is (> 0 inside).
double boxDepth(const Vec3d& p, const Vec3d& half) {
  return std::min({half.x - std::abs(p.x), half.y - std::abs(p.y), half.z - std::abs(p.z)});
}

// Whether a straight path from `a` to `b` (box coordinates, both outside the
// box of half sizes `half`) went through the box: inside it somewhere
// deeper than kThroughShare of its thinnest half size (a box thinner than
// the step, crossed, or a post passed through). Its entry face: `axis` and
// `side`. A path that only cuts a corner, an edge or a rim (a vertex
// sliding over a ridge or skimming a fence's top by a hair every step) is
// not caught: pulled back, it would be held there.
bool pathGoesThroughBox(const Vec3d& a, const Vec3d& b, const Vec3d& half, int& axis, double& side) {
  if (boxDepth(a, half) > 0.0) return false;  // it began inside: not a path through
  // Both ends beyond one face: never inside (what the slabs below would
  // find too, without their divisions: most paths tested are such).
  for (int i = 0; i < 3; ++i)
    if ((a[i] >= half[i] && b[i] >= half[i]) || (a[i] <= -half[i] && b[i] <= -half[i])) return false;
  double enter = -1e300, leave = 1e300;
  axis = -1;
  for (int i = 0; i < 3; ++i) {
    const double d = b[i] - a[i];
    if (std::abs(d) < 1e-300) {
      if (!(std::abs(a[i]) < half[i])) return false;  // beside the slab, never in it
      continue;
    }
    double s0 = (-half[i] - a[i]) / d, s1 = (half[i] - a[i]) / d;
    if (s0 > s1) std::swap(s0, s1);
    if (s0 > enter) enter = s0, axis = i;  // (a start on a face enters at 0)
    leave = std::min(leave, s1);
  }
  enter = std::max(enter, 0.0);
  leave = std::min(leave, 1.0);
  if (axis < 0 || !(enter < leave)) return false;
  // The depth along the path is concave (a minimum of linear pieces), so a
  // ternary search finds its deepest point.
  double lo = enter, hi = leave;
  for (int it = 0; it < 48; ++it) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (boxDepth(a + (b - a) * m1, half) < boxDepth(a + (b - a) * m2, half))
      lo = m1;
    else
      hi = m2;
  }
  const double thinnest = std::min({half.x, half.y, half.z});
  if (!(boxDepth(a + (b - a) * (0.5 * (lo + hi)), half) > kThroughShare * thinnest)) return false;
  side = b[axis] > a[axis] ? -1.0 : 1.0;
  return true;
}

// Out through the face nearest x, or, when the vertex came from outside
// (`from`, where it was, relative to the box then), through the face it
// came in by: a vertex driven deep in (by a handle, by the solve's goals)
// goes back the way it came instead of out of the far side. A vertex
// outside at the end whose path went through the box within the step (a
// box thinner than the step) goes back onto the plane of the face it
// entered by.
bool boxPenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, const Vec3d* from, double& depth,
                    Vec3d& normal) {
  auto local = [&](const Vec3d& at) {  // at relative to the box's offset
    const Vec3d r = at - c.center;
    return Vec3d{dot(r, c.turn.c0), dot(r, c.turn.c1), dot(r, c.turn.c2)};
  };
  const Vec3d here = local(x - offset);
  auto largestGap = [&](const Vec3d& l, int& axis) {
    double gap = -1e300;  // the largest of |l| - half: minus the distance to the nearest face
    for (int a = 0; a < 3; ++a) {
      const double g = std::abs(l[a]) - c.half[a];
      if (g > gap) gap = g, axis = a;
    }
    return gap;
  };
  int nearest = 0;
  const double gap = largestGap(here, nearest);
  if (!(gap < 0.0)) {
    if (!from) return false;
    int entry = 0;
    double side = 1.0;
    if (!pathGoesThroughBox(local(*from), here, c.half, entry, side)) return false;
    depth = c.half[entry] - side * here[entry];
    normal = c.turn.col(entry) * side;
    return depth > 0.0;
  }
  double side = here[nearest] < 0.0 ? -1.0 : 1.0;
  depth = -gap;
  if (from) {
    int entry = 0;
    const Vec3d there = local(*from);
    if (largestGap(there, entry) > 0.0) {
      side = there[entry] < 0.0 ? -1.0 : 1.0;
      nearest = entry;
      depth = c.half[entry] - side * here[entry];
    }
  }
  normal = c.turn.col(nearest) * side;
  return true;
}

double skin(const Vec3d& x) {
  const double scale = std::max({1.0, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  return kSkinUlps * double(FLT_EPSILON) * scale;
}

// Moves x out of every collider it is in (a few passes: out of one may be
// into another); calls hit(collider, depth, normal) for each. True if moved.
// `from`: where the vertex was at the start of the step, and the colliders
// then (`then`), for a box's entry face and for a path that went through a
// collider; without `paths` (`from` only guessed) neither, and a vertex
// inside leaves by the nearest face.
template <typename Hit>
bool moveOut(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets, std::span<const Vec3d> then,
             const Vec3f& from, bool paths, Vec3f& x, Hit&& hit) {
  bool touched = false;
  for (int pass = 0; pass < kContactPasses; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i < colliders.size(); ++i) {
      const Vec3d at = x.cast<double>();
      const Vec3d before = from.cast<double>() - then[i];
      double depth = 0.0;
      Vec3d n{};
      if (!colliderPenetration(colliders[i], offsets[i], at, depth, n, paths ? &before : nullptr)) continue;
      // Out along the normal, and Coulomb friction on how far the vertex
      // slid along the surface since the step began (relative to the
      // collider): a slide under friction times the depth pushed out is
      // undone, a longer one shortened by that much (position-based
      // friction, as between pieces: src/sim/piece_contact.hpp).
      Vec3d slide = (at - from.cast<double>()) - (offsets[i] - then[i]);
      slide = slide - n * dot(slide, n);
      const double length = norm(slide), reach = colliders[i].friction * depth;
      const Vec3d stop = length <= reach ? slide : slide * (reach / std::max(length, 1e-300));
      x = (at + n * (depth + skin(at)) - stop).cast<float>();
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

bool colliderPenetration(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double& depth, Vec3d& normal,
                         const Vec3d* from) {
  switch (c.shape) {
    case ColliderSpec::Shape::Plane: return planePenetration(c, offset, x, depth, normal);
    case ColliderSpec::Shape::Box: return boxPenetration(c, offset, x, from, depth, normal);
    case ColliderSpec::Shape::Sphere: return spherePenetration(c, offset, x, from, depth, normal);
  }
  return false;
}

bool colliderNear(const ColliderShape& c, const Vec3d& offset, const Vec3d& x, double margin) {
  switch (c.shape) {
    case ColliderSpec::Shape::Plane: return dot(x - c.point - offset, c.normal) < margin;
    case ColliderSpec::Shape::Sphere: return norm(x - c.center - offset) < c.radius + margin;
    case ColliderSpec::Shape::Box: {
      const Vec3d r = x - c.center - offset;
      const Vec3d local{dot(r, c.turn.c0), dot(r, c.turn.c1), dot(r, c.turn.c2)};
      for (int a = 0; a < 3; ++a)
        if (std::abs(local[a]) - c.half[a] >= margin) return false;
      return true;
    }
  }
  return false;
}

void colliderOffsets(const std::vector<ColliderSpec>& specs, double t, std::vector<Vec3d>& out) {
  out.resize(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) out[i] = keyframeOffset(specs[i].keyframes, t);
}

void collideVertices(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets,
                     std::span<const Vec3d> then, std::span<const Vec3d> velocities, const Vec3d& gravity,
                     const std::vector<uint8_t>& pinned, std::span<const Vec3f> start, TetMesh& mesh,
                     ContactStats& stats) {
  stats.contacts.clear();
  if (colliders.empty()) return;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (pinned[v] || !mesh.vertexValid[v]) continue;
    VertexContact contact{uint32_t(v), 0, {}, 0.0f};
    auto hit = [&](std::size_t i, double depth, const Vec3d& n) {
      const double approach = std::max(0.0, -dot(mesh.vel[v].cast<double>() - velocities[i], n));
      // Where it crossed the surface it was slower by what gravity added
      // over the depth: u^2 = v^2 - 2 g_n depth (g_n: gravity into it).
      const double into = std::max(0.0, -dot(gravity, n));
      const double crossing = std::sqrt(std::max(0.0, approach * approach - 2.0 * into * depth));
      contact.collider = uint32_t(i);
      contact.normal = n.cast<float>();
      contact.approach = std::max(contact.approach, float(crossing));
    };
    if (moveOut(colliders, offsets, then, start[v], true, mesh.pos[v], hit)) stats.contacts.push_back(contact);
  }
}

void pushOut(std::span<const ColliderShape> colliders, std::span<const Vec3d> offsets, std::span<const Vec3d> then,
             std::span<const uint32_t> vertices, std::span<const Vec3f> start, std::vector<Vec3f>& p, bool paths) {
  for (uint32_t v : vertices)
    moveOut(colliders, offsets, then, start[v], paths, p[v], [](std::size_t, double, const Vec3d&) {});
}

}  // namespace csmfrac
