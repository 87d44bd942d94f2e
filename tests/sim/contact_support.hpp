// What the contact tests share: a floor, the heights of a world's valid
// vertices, a check of how deep a vertex is inside another piece, and how
// deep a point is inside a collider (with the collider's offset at a
// time), both independent of the solver's.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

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

// Whether p is inside tet t (all four barycentric volumes positive).
inline bool insideTet(const TetMesh& m, std::size_t t, const Vec3d& p) {
  Vec3d x[4];
  for (int i = 0; i < 4; ++i) x[i] = m.pos[m.tets[t][i]].cast<double>();
  const double v = signedTetVolume(x[0], x[1], x[2], x[3]);
  if (!(v > 0.0)) return false;
  return signedTetVolume(p, x[1], x[2], x[3]) > 0.0 && signedTetVolume(x[0], p, x[2], x[3]) > 0.0 &&
         signedTetVolume(x[0], x[1], p, x[3]) > 0.0 && signedTetVolume(x[0], x[1], x[2], p) > 0.0;
}

// The distance from p to triangle abc (by sampling its plane's nearest
// point and clamping to the edges: the nearest of the plane point when it
// is inside, or of the three edges).
inline double distanceToTriangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  auto segment = [&](const Vec3d& u, const Vec3d& w) {
    const Vec3d d = w - u;
    const double t = std::clamp(dot(p - u, d) / std::max(dot(d, d), 1e-300), 0.0, 1.0);
    return norm(p - (u + d * t));
  };
  const Vec3d n = cross(b - a, c - a);
  const double area = norm(n);
  double best = std::min({segment(a, b), segment(b, c), segment(c, a)});
  if (area > 0.0) {
    const Vec3d q = p - n * (dot(p - a, n) / (area * area));
    const bool inside = dot(cross(b - a, q - a), n) >= 0.0 && dot(cross(c - b, q - b), n) >= 0.0 &&
                        dot(cross(a - c, q - c), n) >= 0.0;
    if (inside) best = std::min(best, norm(p - q));
  }
  return best;
}

// How deep p is inside another piece than `own`: if a tet of piece q holds
// it, its distance to q's surface (every boundary triangle of q). Checked
// against every tet and triangle (no hash: independent of the solver's
// src/sim/piece_contact.cpp).
inline double deepestInOthers(const World& w, const Vec3d& p, uint32_t own) {
  const TetMesh& m = w.mesh();
  const std::span<const uint32_t> piece = w.vertexPieces();
  double deepest = 0.0;
  std::vector<uint32_t> done;
  for (std::size_t t = 0; t < m.tetCount(); ++t) {
    const uint32_t q = piece[m.tets[t][0]];
    if (!m.tetValid[t] || q == own || std::find(done.begin(), done.end(), q) != done.end()) continue;
    if (!insideTet(m, t, p)) continue;
    done.push_back(q);
    const BoundarySurface& surface = w.surface();
    double nearest = 1e300;
    for (const Tri& tri : surface.triangles)
      if (piece[tri[0]] == q)
        nearest = std::min(nearest, distanceToTriangle(p, m.pos[tri[0]].cast<double>(), m.pos[tri[1]].cast<double>(),
                                                       m.pos[tri[2]].cast<double>()));
    deepest = std::max(deepest, nearest);
  }
  return deepest;
}

// How far inside the shape x is (> 0 inside), written out from the
// definitions in docs/scenes.md, independently of src/sim/colliders.cpp.
inline double depthInside(const ColliderSpec& c, const Vec3d& offset, const Vec3d& x) {
  switch (c.shape) {
    case ColliderSpec::Shape::Plane: return -dot(x - c.point - offset, c.normal / norm(c.normal));
    case ColliderSpec::Shape::Sphere: return c.radius - norm(x - c.center - offset);
    case ColliderSpec::Shape::Box: {
      // Turn x back about the box's centre by -degrees (Rodrigues).
      const Vec3d k = c.rotate.axis / norm(c.rotate.axis);
      const double a = -c.rotate.degrees * kRadiansPerDegree;
      const Vec3d center = (c.boxMin + c.boxMax) * 0.5 + offset;
      const Vec3d r = x - center;
      const Vec3d local = r * std::cos(a) + cross(k, r) * std::sin(a) + k * (dot(k, r) * (1.0 - std::cos(a)));
      const Vec3d half = (c.boxMax - c.boxMin) * 0.5;
      double inside = 1e300;
      for (int i = 0; i < 3; ++i) inside = std::min(inside, half[i] - std::abs(local[i]));
      return inside;
    }
  }
  return 0.0;
}

inline Vec3d offsetAt(const ColliderSpec& c, double t) {
  if (c.keyframes.empty()) return {};
  if (t <= c.keyframes.front().timeSeconds) return c.keyframes.front().offset;
  for (std::size_t i = 1; i < c.keyframes.size(); ++i)
    if (t < c.keyframes[i].timeSeconds) {
      const Keyframe& a = c.keyframes[i - 1];
      const Keyframe& b = c.keyframes[i];
      return a.offset + (b.offset - a.offset) * ((t - a.timeSeconds) / (b.timeSeconds - a.timeSeconds));
    }
  return c.keyframes.back().offset;
}

}  // namespace csmfrac::test
