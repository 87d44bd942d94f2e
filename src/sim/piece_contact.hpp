// Contact between pieces (scene "contact", docs/contact.md): a vertex of
// one piece that ended a step inside a tet of another is paired with the
// nearest surface triangle of that piece, and the contact solve
// (src/world/contact_stage.cpp) pushes the pair apart in its iterations,
// position-based dynamics' vertex-triangle constraint, split by mass.
//
// Found with two spatial hashes rebuilt every step (Teschner et al. 2003's
// hashing of tets, counting-sorted so a build is two passes and nothing is
// allocated once the tables have grown): the valid tets by their bounding
// boxes, and the surface triangles. Only surface vertices are tested (an
// inner vertex cannot be the first to enter), and only when there are two
// pieces or more, so an unbroken object pays nothing.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

// Items (tets or triangles) by the hash cells their bounding boxes cover.
struct CellHash {
  float cell = 1.0f;
  uint32_t mask = 0;              // table size - 1 (a power of two)
  std::vector<uint32_t> start;    // per table slot: where its items begin in `items`
  std::vector<uint32_t> items;
  std::vector<uint32_t> count;    // scratch of the build
  std::vector<uint32_t> large;    // items too big to hash (boxes over 4 cells along an axis): every query looks at them
  uint32_t slot(int x, int y, int z) const;
  // The items in the cell holding p (a superset of those whose boxes hold it).
  std::span<const uint32_t> at(const Vec3f& p) const;
};

// One vertex inside another piece, and where it leaves it.
struct PiecePair {
  uint32_t vertex = 0;
  std::array<uint32_t, 3> triangle{};  // the other piece's nearest surface triangle
  std::array<float, 3> weight{};       // the nearest point on it, barycentric
  Vec3f normal{};                      // its outward normal
  float depth = 0.0f;                  // how far inside, when found
};

struct PieceContactScratch {
  std::vector<Vec3f> lo, hi, overlapLo, overlapHi;  // per piece: its box; where it overlaps the others'
  std::vector<float> moved;                         // per piece: the most a vertex of it moved this step
  uint32_t mostMoved = 0;                           // the piece that moved most; how far, and the next most
  float mostMove = 0.0f, nextMove = 0.0f;
  std::vector<uint32_t> order;                      // pieces by their boxes' low x (the sweep)
  CellHash tets, triangles;
  std::vector<uint8_t> onSurface;
  std::vector<PiecePair> pairs;
};

// A resting contact's memory (docs/contact.md, "Pairs between pieces"):
// per vertex, the triangle it was paired with at the end of the last step
// ({kInvalidIndex, ...}: none), and how far a vertex may move against its
// triangle in a step and still be resting (what gravity moves it in one
// step, |g| dt^2).
struct RestingPairs {
  std::span<const std::array<uint32_t, 3>> triangle;
  float move = 0.0f;
};

// The pairs of this step: every valid surface vertex of `surface` (pinned
// ones too: a held piece pushes what it enters) inside a valid tet of
// another piece by more than `tolerance`,
// paired with that piece's nearest surface triangle within two hash cells.
// With `resting` (and `start`), a vertex paired with the same triangle at
// the end of the last step stays paired while it is inside at all, if it moved against
// that triangle by less than `resting.move` in the step: the solve puts a
// pair back at the tolerance, so a resting vertex would otherwise be on
// the edge of being found, and a stack would rock (docs/contact.md).
// With `start` (where every vertex began the step), a vertex that moved
// more than `tolerance` and whose path entered another piece through one
// of its surface triangles is paired with that triangle instead, inside
// that piece or past it (continuous detection: a ball does not go through
// a plate thinner than its step), when it ended more than `tolerance`
// behind it. `cell` is the hash's cell size (a few edge lengths).
// Pieces whose boxes (swept, with `start`) do not overlap (sort and sweep
// on x) are not looked at further.
void findPiecePairs(const TetMesh& mesh, const std::vector<uint32_t>& vertexPiece, uint32_t pieces,
                    const BoundarySurface& surface, float cell, float tolerance, PieceContactScratch& s,
                    std::span<const Vec3f> start = {}, const RestingPairs& resting = {});

// (These two: src/sim/piece_pairs.cpp.)
// One pass over the pairs on positions p: each vertex more than `allowed`
// behind its triangle's plane (through the pair's nearest point, as p has
// it now) moves out to that depth and the triangle's corners back, by
// inverse mass (`fixed` vertices do not move). Out to `allowed`, not to
// the plane: a resting vertex, which sinks a little every step, then goes
// back to where it was and keeps no speed from the push. Friction acts on
// how far the vertex slid along the triangle since `start` (the positions
// the step began at): a slide under `friction` times the depth is undone,
// a longer one shortened by that much.
void projectPiecePairs(std::span<const PiecePair> pairs, float allowed, float friction, const std::vector<float>& mass,
                       const std::vector<uint8_t>& fixed, const std::vector<Vec3f>& start, std::vector<Vec3f>& p);

// After the solve, on its positions p: each pair whose vertex is still
// within `allowed` of its triangle's plane (or behind it) and approaching
// it has that approach removed, split by inverse mass as the positions are
// (an inelastic contact: the velocity the positions give keeps the part of
// a step's approach made before the surface was reached, and a fast piece
// then runs on into the other one the next step). Takes energy out, never
// puts it in.
void stopPairApproach(std::span<const PiecePair> pairs, float allowed, const std::vector<float>& mass,
                      const std::vector<uint8_t>& fixed, const std::vector<Vec3f>& p, std::vector<Vec3f>& vel);

}  // namespace csmfrac
