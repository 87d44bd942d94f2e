// The contact stage: after the integration, the vertices that ended the
// step inside a collider go back to its surface, and the pieces they
// belong to are solved again on where the step put them (docs/contact.md).
//
// Why a solve, and not the projection alone. The thesis's step fits the
// clusters to where the vertices are at its start and moves them by their
// velocities after; a cluster learns that its neighbour stopped one step
// late. Projected alone, a cube landing at 4.4 m/s at 60 Hz stops its
// bottom layer and runs the rest 7 cm into it before the sweeps react: it
// squashes to 60% of its height and springs back like rubber, higher than
// it fell with no bounce asked for (measured: docs/contact.md). So the
// pieces in contact are shape-matched once more, Gauss-Seidel over their
// clusters with the positions the step ended at (inertia already in them:
// position-based dynamics' predicted positions) and the colliders pushing
// out after every iteration, up to as many iterations as the material's
// sweeps (fewer once it settles, contact.settle): the contact then reaches
// through the material as a handle's pull does, in the same step. What the
// solve moved becomes velocity (v += dx / dt).
//
// The velocity left is then the piece's: sequential impulses per piece,
// the piece as a rigid body (src/sim/contact_impulses.hpp), give each
// contact restitution times its approach above kRestitutionSpeed and
// Coulomb friction, so a body bounces and slides as a whole. A bouncing
// piece leaves with at most the kinetic energy it came with less the
// potential energy the push-out gave it. Contact between pieces
// (src/sim/piece_contact.hpp) is a constraint in the same iterations. The
// solve sweeps only the clusters of the pieces in contact, and their
// stretch is analysed on its result, so an impact can break them.
#include <algorithm>
#include <cmath>

#include "sim/contact_impulses.hpp"
#include "sim/sweeps.hpp"
#include "world/world_state.hpp"

namespace csmfrac {

void World::State::stageContact(const StepContext& ctx) {
  const bool betweenPieces = settings.contact.enabled && sim.pieces.count >= 2;
  if (sim.colliders.empty() && !betweenPieces) return;
  TetMesh& mesh = sim.mesh;
  ContactSolve& cs = sim.contactSolve;
  colliderOffsets(settings.colliders, ctx.t, sim.colliderStart);
  colliderOffsets(settings.colliders, ctx.tNext, sim.colliderEnd);
  sim.colliderVelocity.resize(sim.colliders.size());
  for (std::size_t i = 0; i < sim.colliders.size(); ++i)
    sim.colliderVelocity[i] = (sim.colliderEnd[i] - sim.colliderStart[i]) / double(ctx.dt);
  cs.before = mesh.vel;
  cs.predicted = mesh.pos;
  cs.start.resize(mesh.vertexCount());  // where the step began: x = x' - dt v
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) cs.start[v] = cs.predicted[v] - cs.before[v] * ctx.dt;
  collideVertices(sim.colliders, sim.colliderEnd, sim.colliderStart, sim.colliderVelocity, settings.solver.gravity,
                  sim.vertices.pinned, cs.start, mesh, sim.contact);
  const bool deepPair = findStepPairs(ctx, betweenPieces);
  if (sim.contact.contacts.empty() && !deepPair) {
    std::fill(cs.touching.begin(), cs.touching.end(), 0);
    rememberRestingPairs(cs.pieces.pairs, true);
    return;
  }
  // A bounce needs an impact: a vertex a collider put back the step before
  // too (a squeeze that pushes it in every step) has no approach to bounce
  // off. The flags are reset when the topology changed (a compaction
  // renumbers the vertices).
  if (cs.touchingVersion != topologyVersion) cs.touching.assign(mesh.vertexCount(), 0);
  cs.touching.resize(mesh.vertexCount(), 0);
  for (VertexContact& c : sim.contact.contacts)
    if (cs.touching[c.vertex]) c.approach = 0.0f;
  markContactPieces();
  rememberRestingPairs(cs.pieces.pairs, true);  // the solve's pairs (those found after it come over them)
  solveContactPositions();
  // The solve analysed the clusters it swept: a later fetch of the rows
  // that stayed on the GPU (World::clusters()) leaves theirs.
  if (sim.gpu && sim.sweptOnGpu) sim.gpu->keepRows(cs.clusters);
  // The velocities from where the vertices end (the push-out and friction
  // included), then the contact impulses on them (the bounce).
  const float invDt = 1.0f / ctx.dt;
  for (uint32_t v : cs.members) {
    mesh.vel[v] += (cs.work[v] - cs.predicted[v]) * invDt;
    mesh.pos[v] = cs.work[v];
  }
  // What the solve moved into another piece (a piece pushed out of one
  // into a third): found again where the solve put the vertices and pushed
  // out once, with no sweep after.
  if (betweenPieces) {
    findPiecePairs(mesh, sim.pieces.vertexPiece, sim.pieces.count, currentSurface(), cs.cell, cs.tolerance, cs.pieces);
    cs.work = mesh.pos;
    projectPiecePairs(cs.pieces.pairs, cs.tolerance, float(settings.contact.friction), mesh.mass, cs.mask, cs.start, cs.work);
    pushOut(sim.colliders, sim.colliderEnd, sim.colliderStart, cs.near, cs.start, cs.work, true);
    for (uint32_t v : cs.members) {
      mesh.vel[v] += (cs.work[v] - mesh.pos[v]) * invDt;
      mesh.pos[v] = cs.work[v];
    }
  }
  // The pairs found after the solve (those its last projection left
  // deeper than the tolerance, and the new ones) lose their approach. Not
  // the solve's own pairs, which it left at the tolerance: with them too,
  // wall_knockdown's deepest vertex went from 7.0 to 11 mm (docs/contact.md).
  stopPairApproach(cs.pieces.pairs, cs.tolerance, mesh.mass, cs.mask, mesh.pos, mesh.vel);
  solveContactImpulses(mesh, sim.pieces.vertexPiece, cs.pieceTouched, cs.members, sim.contact.contacts, sim.colliders,
                       sim.colliderVelocity, mesh.vel, cs.impulses);
  capBounceEnergy();
  std::fill(cs.touching.begin(), cs.touching.end(), 0);
  for (const VertexContact& c : sim.contact.contacts) cs.touching[c.vertex] = 1;
  cs.touchingVersion = topologyVersion;
  rememberRestingPairs(cs.pieces.pairs, false);
}

// The pairs the step ends with, for the next step's RestingPairs: `pairs`
// afresh, or over what the step remembered already (a vertex's later pair
// wins). Nothing is stored where there is nothing to remember.
void World::State::rememberRestingPairs(std::span<const PiecePair> pairs, bool afresh) {
  ContactSolve& cs = sim.contactSolve;
  if (afresh) {
    cs.restingVersion = topologyVersion;
    cs.restingTriangle.clear();
  }
  if (pairs.empty()) return;
  if (cs.restingTriangle.empty())
    cs.restingTriangle.assign(sim.mesh.vertexCount(), {kInvalidIndex, kInvalidIndex, kInvalidIndex});
  for (const PiecePair& c : pairs) cs.restingTriangle[c.vertex] = c.triangle;
}

// The step's pairs between pieces (none with one piece, or contact off):
// whether one is past the tolerance. Only such a pair puts a piece in the
// solve; a resting pair within it holds apart what the solve moves (a
// piece outside the solve is held fixed, as in the push-out after it).
bool World::State::findStepPairs(const StepContext& ctx, bool betweenPieces) {
  ContactSolve& cs = sim.contactSolve;
  cs.pieces.pairs.clear();
  if (!betweenPieces) return false;
  // A resting pair lasts while its vertex stays inside (the memory is only
  // of the same topology: a cut or a compaction renumbers).
  RestingPairs resting;
  if (cs.restingVersion == topologyVersion) resting.triangle = cs.restingTriangle;
  resting.move = float(norm(settings.solver.gravity)) * ctx.dt * ctx.dt;
  findPiecePairs(sim.mesh, sim.pieces.vertexPiece, sim.pieces.count, currentSurface(), cs.cell, cs.tolerance,
                 cs.pieces, cs.start, resting);
  return std::any_of(cs.pieces.pairs.begin(), cs.pieces.pairs.end(),
                     [&](const PiecePair& c) { return c.depth > cs.tolerance; });
}

// The pieces in contact, what they hit, and their free vertices (the rest
// is masked for the solve).
void World::State::markContactPieces() {
  const TetMesh& mesh = sim.mesh;
  ContactSolve& cs = sim.contactSolve;
  const std::vector<uint32_t>& piece = sim.pieces.vertexPiece;
  const std::vector<uint8_t>& pinned = sim.vertices.pinned;
  cs.pieceTouched.assign(sim.pieces.count, 0);
  cs.pieceMoved.assign(sim.pieces.count, 0);
  cs.pieceRestitution.assign(sim.pieces.count, 0.0);
  for (const VertexContact& c : sim.contact.contacts) {
    const uint32_t p = piece[c.vertex];
    if (p >= sim.pieces.count) continue;
    cs.pieceTouched[p] = 1;
    const Vec3d& vc = sim.colliderVelocity[c.collider];
    if (vc.x != 0.0 || vc.y != 0.0 || vc.z != 0.0) cs.pieceMoved[p] = 1;
    if (c.approach > kRestitutionSpeed)
      cs.pieceRestitution[p] = std::max(cs.pieceRestitution[p], sim.colliders[c.collider].restitution);
  }
  for (const PiecePair& pair : cs.pieces.pairs) {
    if (!(pair.depth > cs.tolerance)) continue;  // a resting pair within the tolerance
    cs.pieceTouched[piece[pair.vertex]] = 1;
    cs.pieceTouched[piece[pair.triangle[0]]] = 1;
  }
  cs.mask = pinned;
  cs.members.clear();
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    const bool free = mesh.vertexValid[v] && !pinned[v] && piece[v] < sim.pieces.count && cs.pieceTouched[piece[v]];
    if (free)
      cs.members.push_back(v);
    else
      cs.mask[v] = 1;
  }
  // Their clusters, in the Gauss-Seidel sweep's order (by centre vertex).
  const ClusterSet& clusters = sim.clusters;
  cs.clusters.clear();
  for (uint32_t c : clusters.clusterOfVertex)
    if (c != kInvalidIndex && clusters.valid[c]) {
      const uint32_t p = piece[clusters.centerVertex[c]];
      if (p < sim.pieces.count && cs.pieceTouched[p]) cs.clusters.push_back(c);
    }
}

// The solve: the material's iterations with the colliders in them, on
// where the step put the vertices (into cs.work).
void World::State::solveContactPositions() {
  ContactSolve& cs = sim.contactSolve;
  cs.work = sim.mesh.pos;
  SweepParams params;
  params.iterations = 1;
  params.analyze = false;
  params.threads = settings.solver.threads;
  params.warmRotationIterations = settings.solver.rotationIterations;
  params.coldRotationIterations = settings.solver.coldRotationIterations;
  // With a modulus the solve is the material's: it goes on from the
  // sweeps' XPBD corrections (their lambda), so an impact strains a
  // compliant piece by what its stiffness and its inertia say. Not under
  // Jacobi: its clusters are weighted for Jacobi's gather, which this
  // Gauss-Seidel solve's compliant steps are not made for, so Jacobi's
  // contact solve is the rigid one (docs/contact.md).
  if (settings.solver.sweep != SweepType::Jacobi) useCompliance(params, sim.compliance);
  // Only vertices near a collider can end an iteration inside one: within
  // a hash cell (two edges) of one where the step put them.
  cs.near.clear();
  for (uint32_t v : cs.members)
    for (std::size_t i = 0; i < sim.colliders.size(); ++i)
      if (colliderNear(sim.colliders[i], sim.colliderEnd[i], cs.work[v].cast<double>(), cs.cell)) {
        cs.near.push_back(v);
        break;
      }
  // The solve stops once settled: when an iteration moved no vertex by
  // more than contact.settle of the tolerance (2%: 50 um at the default
  // 1 cm thickness). A resting pile settles in a part of them
  // (wall_knockdown: 28 of 100 a step on average, a resting cube 29); an
  // impact runs them all. 0 runs them all. What it costs in stillness is
  // in docs/contact.md, its speed in docs/performance.md.
  const float friction = float(settings.contact.friction);
  const float settled = float(settings.contact.settle) * cs.tolerance;
  const bool settles = settled > 0.0f;  // (settle 0: every iteration, nothing to compare)
  cs.previous.resize(cs.members.size());
  for (int k = 0; k < settings.material.iterations; ++k) {
    if (settles)
      for (std::size_t i = 0; i < cs.members.size(); ++i) cs.previous[i] = cs.work[cs.members[i]];
    sweepGaussSeidelClusters(sim.clusters, cs.work, cs.mask, params, cs.clusters);
    projectPiecePairs(cs.pieces.pairs, cs.tolerance, friction, sim.mesh.mass, cs.mask, cs.start, cs.work);
    pushOut(sim.colliders, sim.colliderEnd, sim.colliderStart, cs.near, cs.start, cs.work, true);
    ++cs.iterations;
    if (!settles) continue;
    float moved = 0.0f;
    for (std::size_t i = 0; i < cs.members.size(); ++i)
      moved = std::max(moved, squaredNorm(cs.work[cs.members[i]] - cs.previous[i]));
    if (moved < settled * settled) break;
  }
  // The stretch the contact left is what fracture reads for these pieces
  // (an impact breaks them); the others keep the sweeps' analysis.
  analyzeClusterList(sim.clusters, cs.work, params, cs.clusters);
}

// A bouncing piece leaves with at most the kinetic energy it came with less
// the potential energy the push-out and the solve gave it (unless a moving
// collider pushed it: that does work on it).
void World::State::capBounceEnergy() {
  TetMesh& mesh = sim.mesh;
  ContactSolve& cs = sim.contactSolve;
  const std::vector<uint32_t>& piece = sim.pieces.vertexPiece;
  const Vec3d gravity = settings.solver.gravity;
  cs.lifted.assign(sim.pieces.count, 0.0);
  cs.came.assign(sim.pieces.count, 0.0);
  cs.leaves.assign(sim.pieces.count, 0.0);
  for (uint32_t v : cs.members) {
    const uint32_t p = piece[v];
    const double m = mesh.mass[v];
    cs.lifted[p] -= m * dot(gravity, (mesh.pos[v] - cs.predicted[v]).cast<double>());
    cs.came[p] += 0.5 * m * dot(cs.before[v].cast<double>(), cs.before[v].cast<double>());
    cs.leaves[p] += 0.5 * m * dot(mesh.vel[v].cast<double>(), mesh.vel[v].cast<double>());
  }
  for (uint32_t v : cs.members) {
    const uint32_t p = piece[v];
    const double allowed = std::max(0.0, cs.came[p] - cs.lifted[p]);
    if (cs.pieceRestitution[p] == 0.0 || cs.pieceMoved[p] || cs.leaves[p] <= allowed) continue;
    mesh.vel[v] *= float(std::sqrt(allowed / cs.leaves[p]));
  }
}

}  // namespace csmfrac
