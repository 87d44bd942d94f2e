// Seeded random drags for the soak (bench/soak.cpp): a stand-in for a user
// tearing the object with the viewer's mouse, reproducible from a seed.
//
// Now and then a drag grabs a surface vertex and the free vertices of its
// piece around it (the viewer takes those within 12% of the object's size),
// moves them along a random direction at a bounded speed for a random
// number of frames, and lets go. The drags are kept to what the scene's own
// loads could do, so that what the health watch sees is the simulation's
// doing, not the script's: the speed is at most --drag-speed (the default
// is about a calm mouse drag on a 1 m object), vertices held by a handle are
// never grabbed (a grab would override the handle and let it snap back on
// release), and a drag starts only inside and ends before it would leave
// the box where HealthWatch counts a vertex as escaped.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "csmfrac/world.hpp"
#include "io/run_health.hpp"

namespace csmfrac::soak {

struct DragLimits {
  double maxSpeed = 0.5;  // m/s of the grabbed vertices
  int minFrames = 15, maxFrames = 90;   // how long a drag lasts
  int minPause = 10, maxPause = 120;    // frames between drags
};

class RandomDrags {
 public:
  RandomDrags(const World& world, const LoadReach& reach, uint64_t seed, const DragLimits& limits);
  // Starts, moves or ends the drag for the coming frame.
  void beforeFrame(World& world);
  uint64_t dragsStarted() const { return m_started; }

 private:
  bool begin(World& world);
  void end(World& world);
  bool inside(const Vec3f& p) const;
  // The world renumbered its vertices: follow the grab, or end it when a
  // grabbed vertex is gone.
  bool followCompaction(World& world);

  std::mt19937_64 m_rng;
  DragLimits m_limits;
  Vec3d m_boxMin{}, m_boxMax{};  // drag targets stay inside
  float m_radius = 0.0f;         // grab radius
  double m_frameSeconds = 0.0;
  int m_pause = 0;               // frames until the next drag
  bool m_active = false;
  int m_framesLeft = 0, m_elapsed = 0;
  Vec3f m_velocity{};
  uint64_t m_compactions = 0;
  uint64_t m_started = 0;
  std::vector<uint32_t> m_vertices;
  std::vector<Vec3f> m_start, m_targets;
  std::vector<uint8_t> m_held;  // scratch: vertices a handle holds
};

}  // namespace csmfrac::soak
