// What is checked before TetGen starts (mesh/tetgen_bridge.cpp): its
// switches, a surface that is closed (mesh/surface_edges.hpp) and encloses
// a volume, and the tets a volume bound implies. TetGen itself ignores
// letters it does not know and takes any number after a letter, so
// "pq1.414a-1zzz9999" ran, and "q0.5" or "a1e-9" ran without bound. Only
// the switches that make sense for a closed surface read from memory are
// accepted, each with its number in a range TetGen finishes in.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

struct TetGenSwitchInfo {
  bool plc = false;         // p: the input is a closed surface (always needed here)
  double maxVolume = 0.0;   // a: the volume bound, 0 without one
  double radiusEdge = 0.0;  // q: the radius-edge bound, 0 without q
};

// The switches TetGen accepts here, for messages.
inline constexpr const char* kTetGenSwitchHelp =
    "p, q[ratio[/angle]], a<volume>, Y, M, T<tolerance>, O[level[/mask]], S<points>, C, z, Q, V";

// Longest switch string accepted (TetGen copies it into a 1024-byte buffer).
inline constexpr std::size_t kMaxTetGenSwitchLength = 256;

// `switches` for a message: bytes outside printable ASCII (and quotes and
// backslashes) as \xNN, cut after 64 characters.
std::string printableSwitches(const std::string& switches);

// Checks `switches`; returns "" and fills `info` when they are valid, or
// one line saying what is wrong (the letter, its position and the rule).
std::string checkTetGenSwitches(const std::string& switches, TetGenSwitchInfo* info = nullptr);

// The fewest tets a volume bound allows: no tet is larger than the bound,
// so a volume V needs at least V / bound of them.
inline double tetCountLowerBound(double volume, double maxVolume) {
  return maxVolume > 0.0 ? volume / maxVolume : 0.0;
}

// Refused before TetGen starts: a volume bound that alone means more tets
// than this (2^24) is a typo, not a mesh anyone can simulate.
inline constexpr double kMaxTetGenTets = double(std::uint64_t{1} << 24);

// Half of the memory this machine (or its container, where a cgroup limit
// is lower) has: TetGen's default memory budget, in bytes.
double defaultTetGenMemoryBytes();

// A closed surface around a volume needs at least 4 points that do not all
// lie in one axis plane (TetGen aborts on a zero extent instead of
// reporting it). Throws Error(Mesh) naming `source`.
void requireVolume(const std::vector<Vec3d>& points, const std::string& source);

// TetGen fills only a closed surface (given one with a hole, it reports no
// tetrahedra and nothing more). Throws Error(Mesh) naming `source`, "the
// surface is not closed: 4 open edges in 1 hole" (or not manifold: edges
// shared by more than two facets), when an edge of the facets is not shared
// by exactly two of them. The facets' indices must be in range.
void requireClosedSurface(const std::vector<std::vector<uint32_t>>& facets, const std::string& source);

// Throws Error(Mesh) naming `source` when the volume bound of `info` alone
// means more than kMaxTetGenTets tets for the volume the facets enclose.
void refuseHugeMesh(const std::vector<Vec3d>& points, const std::vector<std::vector<uint32_t>>& facets,
                    const TetGenSwitchInfo& info, const std::string& switches, const std::string& source);

}  // namespace csmfrac
