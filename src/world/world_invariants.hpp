// The invariants a world keeps through every step and every cut, checked in
// one place so that the fracture tests and the soak run (bench/soak.cpp)
// hold a world to the same rules. Each check reads the world only.
#pragma once

#include <string>

#include "csmfrac/world.hpp"

namespace csmfrac {

// Cuts split tets and masses are summed in double, so rest volume and mass
// drift only by round-off; this share of their value as loaded is allowed.
inline constexpr double kConservationTolerance = 1e-6;

// What the world held as loaded, to compare with later.
struct InvariantBaseline {
  double restVolume = 0.0;
  double mass = 0.0;
};
InvariantBaseline invariantBaseline(const World& world);

// The first invariant the world breaks, as one line naming it and the tet,
// vertex, piece or cluster at fault; "" when all hold. In this order:
// rest volume and mass conserved (kConservationTolerance), every valid tet
// of positive rest volume, every valid vertex's position and velocity
// finite, the world's piece labels the same partition as computePieces,
// no cluster with members in two pieces, every fracture event a crack
// (crack faces), and the boundary of every piece closed and oriented.
std::string brokenInvariant(const World& world, const InvariantBaseline& baseline);

}  // namespace csmfrac
