#include "render/collider_mesh.hpp"

#include <cmath>

#include "core/mat3.hpp"

namespace csmfrac::render {

namespace {

constexpr int kSphereSlices = 32, kSphereStacks = 16;

void push(std::vector<DrawVertex>& out, const Vec3d& p, const Vec3d& n) {
  DrawVertex v{};
  for (int k = 0; k < 3; ++k) {
    v.position[k] = float(p[k]);
    v.normal[k] = float(n[k]);
  }
  v.color[0] = kColliderColor.r;
  v.color[1] = kColliderColor.g;
  v.color[2] = kColliderColor.b;
  out.push_back(v);
}

// A flat quad a-b-c-d (in order round it) with normal n.
void quad(std::vector<DrawVertex>& out, const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d, const Vec3d& n) {
  for (const Vec3d* p : {&a, &b, &c, &a, &c, &d}) push(out, *p, n);
}

void box(const ColliderSpec& spec, const Vec3d& offset, std::vector<DrawVertex>& out) {
  const Vec3d axis = spec.rotate.axis / norm(spec.rotate.axis);
  const Mat3d turn = Quatd::fromAxisAngle(axis, spec.rotate.degrees * kRadiansPerDegree).toMatrix();
  const Vec3d center = (spec.boxMin + spec.boxMax) * 0.5 + offset, half = (spec.boxMax - spec.boxMin) * 0.5;
  auto corner = [&](double sx, double sy, double sz) {
    return center + turn * Vec3d{sx * half.x, sy * half.y, sz * half.z};
  };
  for (int a = 0; a < 3; ++a)
    for (double side : {-1.0, 1.0}) {
      // The face at `side` along axis a, its corners round it.
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      Vec3d s[4];
      const double round[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int i = 0; i < 4; ++i) {
        double k[3];
        k[a] = side;
        k[b] = round[i][0];
        k[c] = round[i][1];
        s[i] = corner(k[0], k[1], k[2]);
      }
      quad(out, s[0], s[1], s[2], s[3], turn.col(a) * side);
    }
}

void sphere(const ColliderSpec& spec, const Vec3d& offset, std::vector<DrawVertex>& out) {
  const Vec3d center = spec.center + offset;
  auto at = [&](int i, int j) {
    const double theta = M_PI * double(j) / kSphereStacks, phi = 2.0 * M_PI * double(i) / kSphereSlices;
    return Vec3d{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
  };
  for (int j = 0; j < kSphereStacks; ++j)
    for (int i = 0; i < kSphereSlices; ++i) {
      const Vec3d n[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
      for (int k : {0, 1, 2, 0, 2, 3}) push(out, center + n[k] * spec.radius, n[k]);
    }
}

void plane(const ColliderSpec& spec, const Vec3d& offset, const Vec3f& target, float extent,
           std::vector<DrawVertex>& out) {
  const Vec3d n = spec.normal / norm(spec.normal), p = spec.point + offset;
  const Vec3d t = target.cast<double>();
  const Vec3d middle = t - n * dot(t - p, n);
  const Vec3d u = normalized(cross(n, std::abs(n.x) < 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0})), w = cross(n, u);
  const double e = extent;
  quad(out, middle - u * e - w * e, middle + u * e - w * e, middle + u * e + w * e, middle - u * e + w * e, n);
}

bool isFloor(const ColliderSpec& c) {
  return c.shape == ColliderSpec::Shape::Plane && c.keyframes.empty() && c.normal.y / norm(c.normal) > kFloorCosine;
}

}  // namespace

void appendColliderTriangles(const std::vector<ColliderSpec>& colliders, double seconds, const Vec3f& target,
                             float extent, std::vector<DrawVertex>& out) {
  for (const ColliderSpec& c : colliders) {
    const Vec3d offset = keyframeOffset(c.keyframes, seconds);
    switch (c.shape) {
      case ColliderSpec::Shape::Box: box(c, offset, out); break;
      case ColliderSpec::Shape::Sphere: sphere(c, offset, out); break;
      case ColliderSpec::Shape::Plane:
        if (!isFloor(c)) plane(c, offset, target, extent, out);
        break;
    }
  }
}

bool floorHeight(const std::vector<ColliderSpec>& colliders, float& y) {
  bool found = false;
  for (const ColliderSpec& c : colliders)
    if (isFloor(c) && (!found || float(c.point.y) > y)) {
      y = float(c.point.y);
      found = true;
    }
  return found;
}

}  // namespace csmfrac::render
