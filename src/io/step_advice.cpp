// Said before the first step: a step that carries something further than
// what it will hit is thick (docs/contact.md, "Fast impacts"). Contact is
// resolved on where a step put the vertices; past a thin object's far face
// they no longer say which side they came from, and the impact crushes the
// thin object or goes through it. dt has to stay constant over a run (the
// material's stiffness goes as 1 / dt²), so it is the scene's to choose,
// and this says what to choose.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/mat3.hpp"
#include "csmfrac/run.hpp"

namespace csmfrac {

namespace {

// The most solver.substeps the scene reader takes.
constexpr double kMaxSubsteps = 1000.0;

// Something that moves (an object, a moving collider) or is hit (an
// object, a box or sphere collider). `up` is against gravity; `side` spans
// the two directions across it.
struct Body {
  std::string name;
  Vec3d velocity{};              // of its fastest initial vertex, or a collider's fastest keyframe segment
  double travel = std::numeric_limits<double>::infinity();  // a collider: how long that segment is
  std::vector<Vec3d> points;     // an object's vertices; a box's eight corners, turned
  Mat3d turn = Mat3d::identity();  // a box's
  Vec3d boxSize{};               // a box collider's, before its turn
  double diameter = 0.0;         // a sphere collider's
  Vec3d center{};
  double low = 0.0, high = 0.0;  // its lowest and highest point along up
  std::array<double, 4> across{};  // its extent across gravity: min and max along side[0], side[1]
  bool object = false;
  bool held = false;             // an object some of whose vertices a fixed or scripted handle holds
  bool hit = false;
  double speed() const { return norm(velocity); }
  // Its extent along the unit direction d: how far something going that way
  // travels through it.
  double extentAlong(const Vec3d& d) const {
    if (diameter > 0.0) return diameter;
    if (object) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec3d& p : points) {
        lo = std::min(lo, dot(p, d));
        hi = std::max(hi, dot(p, d));
      }
      return hi - lo;
    }
    return std::abs(dot(d, turn.c0)) * boxSize.x + std::abs(dot(d, turn.c1)) * boxSize.y +
           std::abs(dot(d, turn.c2)) * boxSize.z;
  }
};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

void setBounds(Body& b, const Vec3d& up, const std::array<Vec3d, 2>& side) {
  b.low = std::numeric_limits<double>::infinity();
  b.high = -b.low;
  b.across = {b.low, b.high, b.low, b.high};
  Vec3d sum{};
  for (const Vec3d& p : b.points) {
    sum += p;
    b.low = std::min(b.low, dot(p, up));
    b.high = std::max(b.high, dot(p, up));
    for (int k = 0; k < 2; ++k) {
      b.across[2 * k] = std::min(b.across[2 * k], dot(p, side[k]));
      b.across[2 * k + 1] = std::max(b.across[2 * k + 1], dot(p, side[k]));
    }
  }
  b.center = sum * (1.0 / double(b.points.size()));
}

// Whether a and b overlap across gravity (one can fall onto the other).
bool overAcross(const Body& a, const Body& b) {
  for (int k = 0; k < 2; ++k)
    if (a.across[2 * k] > b.across[2 * k + 1] || b.across[2 * k] > a.across[2 * k + 1]) return false;
  return true;
}

void fastestSegment(const std::vector<Keyframe>& keys, Body& b) {
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const double span = keys[i].timeSeconds - keys[i - 1].timeSeconds;
    if (!(span > 0.0)) continue;
    const Vec3d step = keys[i].offset - keys[i - 1].offset;
    const Vec3d v = step * (1.0 / span);
    if (norm(v) > b.speed()) {
      b.velocity = v;
      b.travel = norm(step);
    }
  }
}

std::vector<Body> objectBodies(const Scene& scene, const World& world, const Vec3d& up,
                               const std::array<Vec3d, 2>& side) {
  const WorldSettings& settings = world.settings();
  const TetMesh& mesh = world.mesh();
  std::vector<uint8_t> held(mesh.vertexCount(), 0);
  const std::vector<std::vector<uint32_t>>& handleVertices = world.handleVertices();
  for (std::size_t h = 0; h < handleVertices.size() && h < settings.handles.size(); ++h)
    if (settings.handles[h].type != HandleSpec::Type::Force)
      for (uint32_t v : handleVertices[h])
        if (v < held.size()) held[v] = 1;
  std::vector<std::pair<uint32_t, uint32_t>> ranges;
  for (const ObjectMotion& o : settings.objectMotions) ranges.emplace_back(o.firstVertex, o.endVertex);
  if (ranges.empty()) ranges.emplace_back(0u, uint32_t(mesh.vertexCount()));
  std::vector<Body> bodies;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    Body b;
    b.name = i < scene.objects.size() ? "object \"" + scene.objects[i].name + "\"" : "the object";
    b.object = b.hit = true;
    for (uint32_t v = ranges[i].first; v < ranges[i].second && v < mesh.vertexCount(); ++v) {
      if (!mesh.vertexValid[v]) continue;
      b.points.push_back(mesh.pos[v].cast<double>());
      b.held = b.held || held[v];
      if (norm(mesh.vel[v].cast<double>()) > b.speed()) b.velocity = mesh.vel[v].cast<double>();
    }
    if (b.points.empty()) continue;
    setBounds(b, up, side);
    bodies.push_back(std::move(b));
  }
  return bodies;
}

void addColliders(const WorldSettings& settings, const Vec3d& up, const std::array<Vec3d, 2>& side,
                  std::vector<Body>& bodies) {
  for (const ColliderSpec& c : settings.colliders) {
    Body b;
    b.name = "collider \"" + c.name + "\"";
    fastestSegment(c.keyframes, b);
    if (c.shape == ColliderSpec::Shape::Plane) {
      // Solid on one side, so nothing passes through it, and as wide as the
      // world: it counts only when it moves (a press), as the fast thing.
      if (!(b.speed() > 0.0)) continue;
      b.points = {c.point};
      setBounds(b, up, side);
      b.across = {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    } else if (c.shape == ColliderSpec::Shape::Sphere) {
      b.hit = true;
      b.diameter = 2.0 * c.radius;
      for (int k = 0; k < 8; ++k)
        b.points.push_back(c.center + Vec3d{k & 1 ? c.radius : -c.radius, k & 2 ? c.radius : -c.radius,
                                            k & 4 ? c.radius : -c.radius});
      setBounds(b, up, side);
    } else {
      b.hit = true;
      b.boxSize = c.boxMax - c.boxMin;
      if (c.rotate.degrees != 0.0 && norm(c.rotate.axis) > 0.0)
        b.turn = Quatd::fromAxisAngle(c.rotate.axis * (1.0 / norm(c.rotate.axis)), c.rotate.degrees * kRadiansPerDegree)
                     .toMatrix();
      const Vec3d centre = (c.boxMin + c.boxMax) * 0.5, half = b.boxSize * 0.5;
      for (int k = 0; k < 8; ++k)
        b.points.push_back(centre + b.turn * Vec3d{k & 1 ? half.x : -half.x, k & 2 ? half.y : -half.y,
                                                   k & 4 ? half.z : -half.z});
      setBounds(b, up, side);
    }
    bodies.push_back(std::move(b));
  }
}

// The first body an object falls onto: the highest of those below it that
// it overlaps across gravity (kInvalidIndex: none, or it does not fall).
std::size_t landingOn(const std::vector<Body>& bodies, std::size_t i, double g) {
  const Body& fast = bodies[i];
  std::size_t best = std::numeric_limits<std::size_t>::max();
  if (!fast.object || fast.held || !(g > 0.0)) return best;
  for (std::size_t j = 0; j < bodies.size(); ++j) {
    const Body& b = bodies[j];
    if (j == i || !b.hit || b.high > fast.low || !overAcross(fast, b)) continue;
    if (best == std::numeric_limits<std::size_t>::max() || b.high > bodies[best].high) best = j;
  }
  return best;
}

}  // namespace

std::vector<std::string> fastImpactWarnings(const Scene& scene, const World& world) {
  const WorldSettings& settings = world.settings();
  const double dt = settings.solver.dtSeconds;
  const double g = norm(settings.solver.gravity);
  const Vec3d up = g > 0.0 ? settings.solver.gravity * (-1.0 / g) : Vec3d{0.0, 1.0, 0.0};
  const Vec3d any = std::abs(up.x) < 0.9 ? Vec3d{1.0, 0.0, 0.0} : Vec3d{0.0, 1.0, 0.0};
  const std::array<Vec3d, 2> side = {normalized(cross(up, any)), normalized(cross(up, normalized(cross(up, any))))};
  std::vector<Body> bodies = objectBodies(scene, world, up, side);
  addColliders(settings, up, side, bodies);
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const Body& fast = bodies[i];
    const std::size_t lands = landingOn(bodies, i, g);
    // The target this one overruns most: its velocity when it gets there
    // (an object falls onto the first thing below it as well; a collider
    // keeps its path's), its move in a step (a collider's no longer than its
    // path's segment), over the target's extent along that velocity.
    double worst = 1.0, worstSpeed = 0.0, worstMove = 0.0, worstExtent = 0.0;
    const Body* target = nullptr;
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      const Body& hit = bodies[j];
      if (j == i || !hit.hit || (!fast.object && !hit.object)) continue;  // colliders never meet
      Vec3d velocity = fast.velocity;
      if (j == lands) {  // falling: the same speed across, and v_up^2 + 2 g h down
        const double vUp = dot(velocity, up);
        velocity = velocity - up * (vUp + std::sqrt(vUp * vUp + 2.0 * g * (fast.low - hit.high)));
      }
      const double speed = norm(velocity);
      if (!(speed > 0.0)) continue;
      const Vec3d along = velocity * (1.0 / speed);
      if (!(dot(hit.center - fast.center, along) > 0.0) && j != lands) continue;  // behind it
      const double extent = hit.extentAlong(along);
      const double move = std::min(speed * dt, fast.travel);
      if (!(extent > 0.0) || !(move / extent > worst)) continue;
      worst = move / extent;
      worstSpeed = speed;
      worstMove = move;
      worstExtent = extent;
      target = &hit;
    }
    if (!target) continue;
    const double step = worstExtent / worstSpeed;
    const double split = std::ceil(dt / step - 1e-9);  // in double: a foil-thin target asks for millions
    const double substeps = split * double(settings.solver.substeps);
    const std::string keep = substeps <= kMaxSubsteps ? "solver.dt " + number(dt / split) + " with solver.substeps " +
                                                            std::to_string(int(substeps)) + " keeps the frame; "
                                                      : "";
    warnings.push_back(fast.name + " can reach " + target->name + " at " + number(worstSpeed) + " m/s: it moves " +
                       number(worstMove) + " m in a step of " + number(dt) + " s, more than " + target->name +
                       " is thick along its path (" + number(worstExtent) +
                       " m), and the impact will crush it or pass through it. A step of at most " + number(step) +
                       " s keeps the move within that thickness (" + keep + "docs/contact.md, \"Fast impacts\")");
  }
  return warnings;
}

std::vector<std::string> firstStepWarnings(const Scene& scene, const World& world) {
  std::vector<std::string> warnings;
  const std::string fallback = world.backendReport().fallback;
  if (!fallback.empty()) warnings.push_back(fallback);
  for (std::string& w : fastImpactWarnings(scene, world)) warnings.push_back(std::move(w));
  return warnings;
}

}  // namespace csmfrac
