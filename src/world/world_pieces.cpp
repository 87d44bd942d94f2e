// Pieces as rigid bodies, and writes to the motion of vertices and pieces
// (World::pieces, setVertexVelocity, addVertexImpulse, setPieceVelocity,
// addPieceImpulse): what a game loop or a script needs to read a piece and
// push it. Every query is one pass over the vertices.
#include <limits>
#include <string>

#include "core/mat3.hpp"
#include "csmfrac/error.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

namespace {

// Mass, centre, momentum, inertia and bounds of every piece, from the
// valid vertices where they are now.
struct PieceSums {
  std::vector<PieceInfo> info;
  std::vector<Mat3d> inertia;  // about the centre of mass
};

PieceSums sumPieces(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t count,
                    const std::vector<uint8_t>& pinned) {
  PieceSums s;
  s.info.resize(count);
  s.inertia.assign(count, Mat3d::zero());
  const float inf = std::numeric_limits<float>::infinity();
  for (uint32_t p = 0; p < count; ++p) {
    s.info[p].piece = p;
    s.info[p].boundsMin = {inf, inf, inf};
    s.info[p].boundsMax = {-inf, -inf, -inf};
  }
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (p >= count || !mesh.vertexValid[v]) continue;
    PieceInfo& piece = s.info[p];
    const double m = mesh.mass[v];
    const Vec3f& x = mesh.pos[v];
    ++piece.vertices;
    piece.mass += m;
    piece.centerOfMass += x.cast<double>() * m;
    piece.linearVelocity += mesh.vel[v].cast<double>() * m;
    piece.boundsMin = {std::min(piece.boundsMin.x, x.x), std::min(piece.boundsMin.y, x.y),
                       std::min(piece.boundsMin.z, x.z)};
    piece.boundsMax = {std::max(piece.boundsMax.x, x.x), std::max(piece.boundsMax.y, x.y),
                       std::max(piece.boundsMax.z, x.z)};
    piece.held = piece.held || pinned[v];
  }
  for (PieceInfo& piece : s.info)
    if (piece.mass > 0.0) {
      piece.centerOfMass = piece.centerOfMass / piece.mass;
      piece.linearVelocity = piece.linearVelocity / piece.mass;
    }
  std::vector<Vec3d> angularMomentum(count);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const uint32_t p = vertexPiece[v];
    if (p >= count || !mesh.vertexValid[v]) continue;
    const double m = mesh.mass[v];
    const Vec3d r = mesh.pos[v].cast<double>() - s.info[p].centerOfMass;
    const double rr = dot(r, r) * m;
    s.inertia[p] += Mat3d::diagonal(rr, rr, rr);
    s.inertia[p].addOuter(r * (-m), r);
    angularMomentum[p] += cross(r, (mesh.vel[v].cast<double>() - s.info[p].linearVelocity) * m);
  }
  for (uint32_t p = 0; p < count; ++p) {
    Mat3d inv;
    if (invert(s.inertia[p], inv)) s.info[p].angularVelocity = inv * angularMomentum[p];
  }
  return s;
}

}  // namespace

std::vector<PieceInfo> World::pieces() const {
  State& s = *m_state;
  std::vector<PieceInfo> info =
      sumPieces(s.sim.mesh, s.sim.pieces.vertexPiece, s.sim.pieces.count, s.sim.vertices.pinned).info;
  for (PieceInfo& piece : info) piece.id = s.sim.pieces.id[piece.piece];
  const TetMesh& mesh = s.sim.mesh;
  for (std::size_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) info[s.sim.pieces.vertexPiece[mesh.tets[t][0]]].restVolume += mesh.tetRestVolume[t];
  return info;
}

uint32_t World::State::freeVertex(uint32_t vertex, const char* what) const {
  const TetMesh& mesh = sim.mesh;
  if (vertex >= mesh.vertexCount() || !mesh.vertexValid[vertex])
    throw Error(ErrorKind::Usage, std::string(what) + ": vertex " + std::to_string(vertex) +
                                      " does not exist (the mesh has " + std::to_string(mesh.vertexCount()) +
                                      " vertices, valid ones only)");
  if (sim.vertices.pinned[vertex])
    throw Error(ErrorKind::Usage, std::string(what) + ": vertex " + std::to_string(vertex) +
                                      " is held by a handle or a grab, which sets its motion");
  return vertex;
}

void World::setVertexVelocity(uint32_t vertex, const Vec3f& velocity) {
  if (!isFinite(velocity)) throw Error(ErrorKind::Usage, "setVertexVelocity: the velocity is not finite");
  m_state->sim.mesh.vel[m_state->freeVertex(vertex, "setVertexVelocity")] = velocity;
}

void World::addVertexImpulse(uint32_t vertex, const Vec3f& impulse) {
  if (!isFinite(impulse)) throw Error(ErrorKind::Usage, "addVertexImpulse: the impulse is not finite");
  TetMesh& mesh = m_state->sim.mesh;
  const uint32_t v = m_state->freeVertex(vertex, "addVertexImpulse");
  const Vec3f velocity = mesh.vel[v] + impulse / mesh.mass[v];
  if (!isFinite(velocity))
    throw Error(ErrorKind::Usage, "addVertexImpulse: the velocity it gives does not fit in single precision");
  mesh.vel[v] = velocity;
}

// Free vertices of `piece` take v = linear + angular x (x - c), plus what
// `keep` says of the velocity they had (1: added, 0: replaced).
void World::State::setPieceMotion(uint32_t piece, const Vec3d& linear, const Vec3d& angular, double keep,
                                  const char* what) {
  if (piece >= sim.pieces.count)
    throw Error(ErrorKind::Usage, std::string(what) + ": piece " + std::to_string(piece) + " does not exist (" +
                                      std::to_string(sim.pieces.count) + " pieces)");
  if (!isFinite(linear) || !isFinite(angular))
    throw Error(ErrorKind::Usage, std::string(what) + ": the motion is not finite");
  const PieceSums sums = sumPieces(sim.mesh, sim.pieces.vertexPiece, sim.pieces.count, sim.vertices.pinned);
  const Vec3d c = sums.info[piece].centerOfMass;
  TetMesh& mesh = sim.mesh;
  auto moves = [&](std::size_t v) {
    return sim.pieces.vertexPiece[v] == piece && mesh.vertexValid[v] && !sim.vertices.pinned[v];
  };
  auto newVelocity = [&](std::size_t v) {
    const Vec3d rigid = linear + cross(angular, mesh.pos[v].cast<double>() - c);
    return (mesh.vel[v].cast<double>() * keep + rigid).cast<float>();
  };
  // All or nothing: a motion past single precision anywhere changes nothing.
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (moves(v) && !isFinite(newVelocity(v)))
      throw Error(ErrorKind::Usage, std::string(what) + ": the velocities it gives do not fit in single precision");
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
    if (moves(v)) mesh.vel[v] = newVelocity(v);
}

void World::setPieceVelocity(uint32_t piece, const Vec3d& linear, const Vec3d& angular) {
  m_state->setPieceMotion(piece, linear, angular, 0.0, "setPieceVelocity");
}

void World::addPieceImpulse(uint32_t piece, const Vec3d& impulse, const Vec3d& point) {
  State& s = *m_state;
  if (!isFinite(impulse) || !isFinite(point))
    throw Error(ErrorKind::Usage, "addPieceImpulse: the impulse or its point is not finite");
  if (piece >= s.sim.pieces.count)
    throw Error(ErrorKind::Usage, "addPieceImpulse: piece " + std::to_string(piece) + " does not exist (" +
                                      std::to_string(s.sim.pieces.count) + " pieces)");
  const PieceSums sums = sumPieces(s.sim.mesh, s.sim.pieces.vertexPiece, s.sim.pieces.count, s.sim.vertices.pinned);
  const PieceInfo& info = sums.info[piece];
  if (!(info.mass > 0.0)) return;
  Mat3d inv;
  Vec3d spin{};
  if (invert(sums.inertia[piece], inv)) spin = inv * cross(point - info.centerOfMass, impulse);
  s.setPieceMotion(piece, impulse / info.mass, spin, 1.0, "addPieceImpulse");
}

}  // namespace csmfrac
