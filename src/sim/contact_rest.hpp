// Which pieces in the contact solve are hit, and which lie at rest
// (docs/contact.md, "What fracture reads after contact").
//
// The contact solve (src/world/contact_stage.cpp) analyses the stretch of
// the clusters it sweeps, so that an impact breaks what it hits. For a
// piece lying still in another, that stretch is not a load. The solve
// pushes a pair's vertex out and lets the shape matching carry the push
// through the material; a sweep carries it one cluster further, so a piece
// many clusters across is never moved out within a step's iterations, the
// next step's sweeps put the pushed vertices back, and the fight repeats.
// Measured on plate_hit with fracture.run_fraction 0: two board pieces
// lying in each other by up to 6 mm for 260 steps, the solve running all
// 100 of its iterations every step, and the stretch it left (1.15, where
// the sweeps saw 1.005) cutting a piece at rest at 1.86 s.
//
// So a piece reads the solve's stretch only where it is not at rest: where
// a collider contact approached faster than gravity accelerates it in one
// step, a moving collider pushes it, or, at a contact or a pair past the
// tolerance, its rigid motion (the piece's mean velocity and spin) or the
// other piece's is that fast. Pieces that lie still keep the sweeps'
// stretch. (What the weight of a still pile strains a piece is then not
// read either; a ball pushing a slab that bends away, or a piece landing,
// is read as before.)
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/contact_impulses.hpp"
#include "sim/piece_contact.hpp"

namespace csmfrac {

struct ContactRestInput {
  const TetMesh& mesh;
  const std::vector<uint32_t>& vertexPiece;
  uint32_t pieces = 0;
  std::span<const uint32_t> members;        // the free vertices of the pieces in the solve
  std::span<const PiecePair> pairs;
  std::span<const VertexContact> contacts;  // what the colliders put back this step
  const std::vector<uint8_t>& moved;        // per piece: pushed by a moving collider
  const std::vector<Vec3f>& velocity;       // at the step's end, before contact
  float tolerance = 0.0f;                   // a pair's depth let be
  float restingSpeed = 0.0f;                // |g| dt
};

struct ContactRestScratch {
  ImpulseScratch body;                // per piece: mass, centre, inertia
  std::vector<Vec3d> velocity, spin;  // per piece: its rigid motion
};

// Per piece, 1 where it is hit (reads the solve's stretch), else 0.
void markHitPieces(const ContactRestInput& in, ContactRestScratch& s, std::vector<uint8_t>& hit);

}  // namespace csmfrac
