// Sequential contact impulses per piece (see the header).
#include "sim/contact_impulses.hpp"

#include <algorithm>
#include <cmath>

namespace csmfrac {

namespace {

// Mass, centre of mass and inertia about it of every touched piece.
void sumPieces(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, std::span<const uint32_t> members,
               ImpulseScratch& s) {
  const std::size_t pieces = s.mass.size();
  s.center.assign(pieces, Vec3d{});
  s.inertia.assign(pieces, Mat3d::zero());
  for (uint32_t v : members) {
    const uint32_t p = vertexPiece[v];
    s.mass[p] += mesh.mass[v];
    s.center[p] += mesh.pos[v].cast<double>() * double(mesh.mass[v]);
  }
  for (std::size_t p = 0; p < pieces; ++p)
    if (s.mass[p] > 0.0) s.center[p] = s.center[p] / s.mass[p];
  for (uint32_t v : members) {
    const uint32_t p = vertexPiece[v];
    const Vec3d r = mesh.pos[v].cast<double>() - s.center[p];
    const double m = mesh.mass[v];
    Mat3d& i = s.inertia[p];
    const double rr = dot(r, r);
    i.c0 += Vec3d{rr, 0.0, 0.0} * m;
    i.c1 += Vec3d{0.0, rr, 0.0} * m;
    i.c2 += Vec3d{0.0, 0.0, rr} * m;
    i.addOuter(r * -m, r);
  }
  s.inverse.assign(pieces, Mat3d::zero());
  for (std::size_t p = 0; p < pieces; ++p)
    if (s.mass[p] > 0.0 && !invert(s.inertia[p], s.inverse[p])) s.inverse[p] = Mat3d::zero();  // a line of vertices
}

// 1 / (what a unit impulse along d at r changes the velocity there by, along d).
double effectiveMass(const ImpulseScratch& s, uint32_t p, const Vec3d& r, const Vec3d& d) {
  const Vec3d rd = cross(r, d);
  const double k = 1.0 / s.mass[p] + dot(rd, s.inverse[p] * rd);
  return k > 0.0 ? 1.0 / k : 0.0;
}

void applyImpulse(ImpulseScratch& s, uint32_t p, const Vec3d& r, const Vec3d& impulse) {
  s.linear[p] += impulse / s.mass[p];
  s.angular[p] += s.inverse[p] * cross(r, impulse);
}

}  // namespace

void solveContactImpulses(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece,
                          const std::vector<uint8_t>& touched, std::span<const uint32_t> members,
                          std::span<const VertexContact> contacts, std::span<const ColliderShape> colliders,
                          std::span<const Vec3d> colliderVelocity, std::vector<Vec3f>& vel, ImpulseScratch& s) {
  const std::size_t pieces = touched.size();
  s.mass.assign(pieces, 0.0);
  s.linear.assign(pieces, Vec3d{});
  s.angular.assign(pieces, Vec3d{});
  sumPieces(mesh, vertexPiece, members, s);
  s.normalImpulse.assign(contacts.size(), 0.0);
  s.target.resize(contacts.size());
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const VertexContact& c = contacts[k];
    s.target[k] = c.approach > kRestitutionSpeed ? float(colliders[c.collider].restitution) * c.approach : 0.0f;
  }
  for (int pass = 0; pass < kImpulseIterations; ++pass) {
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const VertexContact& c = contacts[k];
      const uint32_t p = vertexPiece[c.vertex];
      if (p >= pieces || !touched[p] || !(s.mass[p] > 0.0)) continue;
      const Vec3d r = mesh.pos[c.vertex].cast<double>() - s.center[p];
      const Vec3d n = c.normal.cast<double>();
      const Vec3d& vc = colliderVelocity[c.collider];
      auto relative = [&] { return vel[c.vertex].cast<double>() + s.linear[p] + cross(s.angular[p], r) - vc; };
      // Normal: leave at the target speed or faster, never pull.
      const double total = std::max(0.0, s.normalImpulse[k] + (s.target[k] - dot(relative(), n)) * effectiveMass(s, p, r, n));
      applyImpulse(s, p, r, n * (total - s.normalImpulse[k]));
      s.normalImpulse[k] = total;
    }
  }
  for (uint32_t v : members) {
    const uint32_t p = vertexPiece[v];
    const Vec3d r = mesh.pos[v].cast<double>() - s.center[p];
    vel[v] += (s.linear[p] + cross(s.angular[p], r)).cast<float>();
  }
}

}  // namespace csmfrac
