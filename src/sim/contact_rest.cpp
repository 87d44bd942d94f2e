// Which pieces in the contact solve are hit (see the header).
#include "sim/contact_rest.hpp"

namespace csmfrac {

namespace {

// Each piece's rigid velocity and spin (about its centre), from `velocity`.
void rigidMotion(const ContactRestInput& in, ContactRestScratch& s) {
  const ImpulseScratch& b = s.body;
  s.velocity.assign(in.pieces, Vec3d{});
  std::vector<Vec3d>& momentum = s.spin;  // the angular momentum first
  momentum.assign(in.pieces, Vec3d{});
  for (uint32_t v : in.members) {
    const uint32_t p = in.vertexPiece[v];
    const Vec3d m = in.velocity[v].cast<double>() * double(in.mesh.mass[v]);
    s.velocity[p] += m;
    momentum[p] += cross(in.mesh.pos[v].cast<double>() - b.center[p], m);
  }
  for (uint32_t p = 0; p < in.pieces; ++p) {
    if (!(b.mass[p] > 0.0)) continue;
    s.velocity[p] = s.velocity[p] / b.mass[p];
    s.spin[p] = b.inverse[p] * momentum[p];
  }
}

Vec3d pointVelocity(const ContactRestScratch& s, uint32_t p, const Vec3d& x) {
  if (!(s.body.mass[p] > 0.0)) return Vec3d{};  // not in the solve: held
  return s.velocity[p] + cross(s.spin[p], x - s.body.center[p]);
}

bool fast(const Vec3d& v, float speed) { return !(dot(v, v) < double(speed) * double(speed)); }

}  // namespace

void markHitPieces(const ContactRestInput& in, ContactRestScratch& s, std::vector<uint8_t>& hit) {
  hit.assign(in.moved.begin(), in.moved.end());
  sumRigidPieces(in.mesh, in.vertexPiece, in.members, in.pieces, s.body);
  rigidMotion(in, s);
  for (const VertexContact& c : in.contacts) {
    const uint32_t p = in.vertexPiece[c.vertex];
    if (p >= in.pieces) continue;
    if (c.approach > in.restingSpeed || fast(pointVelocity(s, p, in.mesh.pos[c.vertex].cast<double>()), in.restingSpeed))
      hit[p] = 1;
  }
  for (const PiecePair& c : in.pairs) {
    if (!(c.depth > in.tolerance)) continue;
    const uint32_t a = in.vertexPiece[c.vertex], b = in.vertexPiece[c.triangle[0]];
    if (a >= in.pieces || b >= in.pieces) continue;
    const Vec3d x = in.mesh.pos[c.vertex].cast<double>();
    const Vec3d va = pointVelocity(s, a, x), vb = pointVelocity(s, b, x);
    if (fast(va, in.restingSpeed) || fast(vb, in.restingSpeed) || fast(vb - va, in.restingSpeed)) hit[a] = hit[b] = 1;
  }
}

}  // namespace csmfrac
