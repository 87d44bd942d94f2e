// How sound a run's state is (robust-fracture issue): what can run away
// after fracture (speed, stretch, inversion, non-finite values, vertices
// that left every place the loads could put them), measured at the end and
// watched every frame for the first sign of instability.
#pragma once

#include <string>

#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"

namespace csmfrac {

// What the loads of a scene can explain, from its handles and gravity.
struct LoadReach {
  Vec3d boxMin{}, boxMax{};  // rest box grown by the largest handle offset and kReachMargin of the object's size
  double handleSpeed = 0.0;  // fastest a handle moves any vertex, m/s
  // The initial motion's fastest vertex, plus twice the fastest collider
  // (what bounces off a moving one can leave at): m/s, it carries vertices
  // by this times t beyond the box.
  double motionSpeed = 0.0;
  Vec3d gravityDir{};        // unit, or zero without gravity: moving that way is falling, not escaping
  double gravity = 0.0;      // |g|
};
LoadReach loadReach(const World& world);

// A vertex may be this many times faster than the fastest handle (plus what
// gravity explains) before the run counts as unstable: a fragment flung by
// a breaking ligament can outrun the hand that pulled it, by a few times.
inline constexpr double kSpeedFactor = 3.0;

// Watches a run frame by frame: the first frame where a vertex is
// non-finite, left the reach box, or outruns the loads, where inverted tets
// hold over 0.1% of the rest volume, or where a tet edge passes 100x its
// rest length, is kept, with what happened, for one warning.
class HealthWatch {
 public:
  explicit HealthWatch(const World& world) : m_reach(loadReach(world)) {}
  // True the first time a frame is unhealthy (then `warning()` says why).
  bool check(const World& world, int frame);
  const std::string& warning() const { return m_warning; }
  int unstableFrame() const { return m_frame; }
  const LoadReach& reach() const { return m_reach; }

 private:
  LoadReach m_reach;
  int m_frame = 0;
  std::string m_warning;
};

// The health of the world as the run left it.
RunHealth measureHealth(const World& world, const HealthWatch& watch);

}  // namespace csmfrac
