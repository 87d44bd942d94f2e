// Seeded random drags (see the header for what they may and may not do).
#include "soak_drags.hpp"

#include <algorithm>
#include <cmath>

namespace csmfrac::soak {

namespace {

// Drag targets keep this share of the reach box's size away from each of
// its faces: the dragged piece trails and swings past its grab a little,
// and that alone should not read as an escape.
constexpr double kBoxInset = 0.1;
// The viewer grabs within 12% of the object's largest extent.
constexpr double kGrabRadiusShare = 0.12;
// Tries at finding a free surface vertex inside the box before waiting.
constexpr int kPickTries = 32;

}  // namespace

RandomDrags::RandomDrags(const World& world, const LoadReach& reach, uint64_t seed, const DragLimits& limits)
    : m_rng(seed), m_limits(limits) {
  const Vec3d size = reach.boxMax - reach.boxMin;
  m_boxMin = reach.boxMin + size * kBoxInset;
  m_boxMax = reach.boxMax - size * kBoxInset;
  Vec3f lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  for (const Vec3f& p : world.restPositions())
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  const Vec3f extent = hi - lo;
  m_radius = float(kGrabRadiusShare) * std::max({extent.x, extent.y, extent.z});
  m_frameSeconds = world.settings().solver.dtSeconds * world.settings().solver.substeps;
  m_pause = std::uniform_int_distribution<int>(m_limits.minPause, m_limits.maxPause)(m_rng);
}

bool RandomDrags::inside(const Vec3f& p) const {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= m_boxMin[a] && p[a] <= m_boxMax[a])) return false;
  return true;
}

bool RandomDrags::begin(World& world) {
  const BoundarySurface& surface = world.surface();
  const TetMesh& mesh = world.mesh();
  if (surface.triangles.empty()) return false;
  m_held.assign(mesh.vertexCount(), 0);
  for (const std::vector<uint32_t>& list : world.handleVertices())
    for (uint32_t v : list) m_held[v] = 1;
  const std::span<const Vec3f> pos = world.positions();
  const std::span<const uint32_t> piece = world.vertexPieces();
  std::uniform_int_distribution<std::size_t> anyTriangle(0, surface.triangles.size() - 1);
  std::uniform_int_distribution<int> anyCorner(0, 2);
  for (int attempt = 0; attempt < kPickTries; ++attempt) {
    const Tri& tri = surface.triangles[anyTriangle(m_rng)];
    const uint32_t seed = tri[anyCorner(m_rng)];
    if (m_held[seed] || !inside(pos[seed])) continue;
    m_vertices.clear();
    m_start.clear();
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
      if (!mesh.vertexValid[v] || m_held[v] || piece[v] != piece[seed]) continue;
      if (squaredNorm(pos[v] - pos[seed]) <= m_radius * m_radius) m_vertices.push_back(v), m_start.push_back(pos[v]);
    }
    std::normal_distribution<float> gauss;
    Vec3f dir{gauss(m_rng), gauss(m_rng), gauss(m_rng)};
    // Away from the surface, as one pulls at an object to tear it: a drag
    // into it would push the grabbed vertices through their neighbours.
    const Vec3f outward = cross(pos[tri[1]] - pos[tri[0]], pos[tri[2]] - pos[tri[0]]);
    if (dot(dir, outward) < 0.0f) dir = dir * -1.0f;
    if (!(norm(dir) > 1e-6f)) dir = normalized(outward);
    const double speed = std::uniform_real_distribution<double>(0.25, 1.0)(m_rng) * m_limits.maxSpeed;
    m_velocity = normalized(dir) * float(speed);
    m_framesLeft = std::uniform_int_distribution<int>(m_limits.minFrames, m_limits.maxFrames)(m_rng);
    m_elapsed = 0;
    m_compactions = world.compactions();
    m_active = true;
    ++m_started;
    return true;
  }
  return false;
}

void RandomDrags::end(World& world) {
  world.releaseGrab();
  m_active = false;
  m_pause = std::uniform_int_distribution<int>(m_limits.minPause, m_limits.maxPause)(m_rng);
}

bool RandomDrags::followCompaction(World& world) {
  m_compactions = world.compactions();
  const std::span<const uint32_t> now = world.grabbedVertices();
  if (now.size() != m_vertices.size()) {
    end(world);
    return false;
  }
  m_vertices.assign(now.begin(), now.end());
  return true;
}

void RandomDrags::beforeFrame(World& world) {
  if (!m_active) {
    if (m_pause-- > 0) return;
    if (!begin(world)) {
      m_pause = m_limits.minPause;
      return;
    }
  }
  if (world.compactions() != m_compactions && !followCompaction(world)) return;
  if (m_framesLeft-- <= 0) return end(world);
  ++m_elapsed;
  const Vec3f delta = m_velocity * float(m_elapsed * m_frameSeconds);
  m_targets.resize(m_start.size());
  for (std::size_t i = 0; i < m_start.size(); ++i) {
    m_targets[i] = m_start[i] + delta;
    // Let go before the grab would carry a vertex out of the box, or of a
    // vertex a cut has left without tets.
    if (!inside(m_targets[i]) || !world.mesh().vertexValid[m_vertices[i]]) return end(world);
  }
  world.grab(m_vertices, m_targets);
}

}  // namespace csmfrac::soak
