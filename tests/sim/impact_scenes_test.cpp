// The shipped scenes where an impact breaks something (scenes/knife_edge.json,
// scenes/slab_drop.json, scenes/plate_hit.json), run as shipped: their outcome, every piece closed
// and outward, nothing deeper than the contact thickness inside a collider
// or another piece at any output frame (checked here against the shapes and
// every tet, independently of the solver), and at rest by the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/mat3.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "io/run_health.hpp"
#include "sim/contact_support.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

// How deep p is inside a collider that does not move (plane or box; the
// scenes here have no sphere), written from the shapes' definitions.
double depthInCollider(const ColliderSpec& c, const Vec3d& p) {
  if (c.shape == ColliderSpec::Shape::Plane) return -dot(p - c.point, c.normal / norm(c.normal));
  EXPECT_EQ(c.shape, ColliderSpec::Shape::Box);
  const Vec3d centre = (c.boxMin + c.boxMax) * 0.5, half = (c.boxMax - c.boxMin) * 0.5;
  Mat3d r = Mat3d::identity();
  if (c.rotate.degrees != 0.0)
    r = Quatd::fromAxisAngle(c.rotate.axis / norm(c.rotate.axis), c.rotate.degrees * kRadiansPerDegree).toMatrix();
  const Vec3d local = r.transposed() * (p - centre);
  return std::min({half.x - std::abs(local.x), half.y - std::abs(local.y), half.z - std::abs(local.z)});
}

struct ImpactOutcome {
  uint32_t pieces = 0;
  uint32_t insideOut = 0;       // pieces whose surface encloses no positive volume
  double deepestCollider = 0.0;  // m, over the output frames
  double deepestPiece = 0.0;     // m, a vertex inside another piece, to that piece's surface
  double thickness = 0.0;        // the contact thickness the scene runs with
  int stillFrom = -1;            // the first frame from which every vertex stays under 1 cm/s
  double finalTopSpeed = 0.0;    // m/s, at the last frame
  uint32_t onTheFloor = 0;       // pieces whose lowest vertex is within the contact thickness of it
  double highestBottom = 0.0;    // m: the highest of the pieces' lowest vertices
  double volumeRatio = 0.0;      // current volume over rest volume, at the end
  std::string unstable;          // the health watch's warning, if any
  uint32_t bigPieces = 0;        // pieces of over 0.003 m3 rest volume
  double ballVolume = 0.0;       // m3: the rest volume of the piece nearest a 0.2 m ball's
  double ballTop = 0.0;          // m: that piece's highest vertex
};

constexpr double kBallVolume = 4.0 / 3.0 * 3.14159265358979323846 * 0.001;  // a 0.2 m ball

double topSpeed(const World& w) {
  double s = 0.0;
  for (std::size_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) s = std::max(s, double(norm(w.velocities()[v])));
  return s;
}

ImpactOutcome runImpactScene(const std::string& name) {
  const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/" + name + ".json");
  World w = makeSceneWorld(scene);
  HealthWatch watch(w);
  ImpactOutcome out;
  // The thickness the world uses: the scene's, or 1% of the largest extent
  // (of the smallest object's, with several).
  auto extent = [&](std::size_t first, std::size_t end) {
    Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::size_t v = first; v < end; ++v) {
      const Vec3f& x = w.mesh().restPos[v];
      lo = {std::min(lo.x, double(x.x)), std::min(lo.y, double(x.y)), std::min(lo.z, double(x.z))};
      hi = {std::max(hi.x, double(x.x)), std::max(hi.y, double(x.y)), std::max(hi.z, double(x.z))};
    }
    return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  };
  double size = extent(0, w.mesh().vertexCount());
  for (const ObjectMotion& o : scene.world.objectMotions) size = std::min(size, extent(o.firstVertex, o.endVertex));
  out.thickness = scene.world.contact.thickness > 0.0 ? scene.world.contact.thickness : 0.01 * size;
  for (int frame = 1; frame <= scene.frames; ++frame) {
    w.stepFrame();
    watch.check(w, frame);
    if (topSpeed(w) >= 0.01)
      out.stillFrom = -1;
    else if (out.stillFrom < 0)
      out.stillFrom = frame;
    // Colliders after every frame (cheap); other pieces every other output
    // frame (every tet of every other piece is looked at).
    const bool pieces = frame % (2 * scene.output.every) == 0;
    for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v) {
      if (!w.mesh().vertexValid[v]) continue;
      const Vec3d p = w.positions()[v].cast<double>();
      for (const ColliderSpec& c : scene.world.colliders) out.deepestCollider = std::max(out.deepestCollider, depthInCollider(c, p));
      if (pieces) out.deepestPiece = std::max(out.deepestPiece, test::deepestInOthers(w, p, w.vertexPieces()[v]));
    }
  }
  out.pieces = uint32_t(w.pieceCount());
  out.finalTopSpeed = topSpeed(w);
  std::map<uint32_t, double> lowest;  // by piece
  for (uint32_t v = 0; v < w.mesh().vertexCount(); ++v)
    if (w.mesh().vertexValid[v]) {
      auto [it, added] = lowest.try_emplace(w.vertexPieces()[v], 1e300);
      it->second = std::min(it->second, double(w.positions()[v].y));
    }
  for (const auto& [p, y] : lowest) {
    out.onTheFloor += y <= out.thickness;
    out.highestBottom = std::max(out.highestBottom, y);
  }
  std::map<uint32_t, double> enclosed;
  const BoundarySurface& surface = w.surface();
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const Tri& t = surface.triangles[i];
    const Vec3d a = w.positions()[t[0]].cast<double>(), b = w.positions()[t[1]].cast<double>(),
                c = w.positions()[t[2]].cast<double>();
    enclosed[surface.piece[i]] += dot(a, cross(b, c)) / 6.0;
  }
  for (const auto& [id, v] : enclosed) out.insideOut += !(v > 0.0);
  out.insideOut += out.pieces - uint32_t(enclosed.size());
  double volume = 0.0, rest = 0.0;
  const TetMesh& m = w.mesh();
  for (std::size_t t = 0; t < m.tetCount(); ++t)
    if (m.tetValid[t]) {
      const Tet& k = m.tets[t];
      volume += signedTetVolume(m.pos[k[0]], m.pos[k[1]], m.pos[k[2]], m.pos[k[3]]);
      rest += m.tetRestVolume[t];
    }
  out.volumeRatio = volume / rest;
  std::map<uint32_t, double> pieceVolume, pieceTop;
  for (std::size_t t = 0; t < m.tetCount(); ++t)
    if (m.tetValid[t]) pieceVolume[w.vertexPieces()[m.tets[t][0]]] += m.tetRestVolume[t];
  for (uint32_t v = 0; v < m.vertexCount(); ++v)
    if (m.vertexValid[v]) {
      auto [it, added] = pieceTop.try_emplace(w.vertexPieces()[v], -1e300);
      it->second = std::max(it->second, double(w.positions()[v].y));
    }
  for (const auto& [p, vol] : pieceVolume) {
    out.bigPieces += vol > 0.003;
    if (std::abs(vol - kBallVolume) < std::abs(out.ballVolume - kBallVolume)) {
      out.ballVolume = vol;
      out.ballTop = pieceTop[p];
    }
  }
  out.unstable = watch.warning();
  test::measured(name + "_pieces", out.pieces);
  test::measured(name + "_deepest_in_collider", out.deepestCollider);
  test::measured(name + "_deepest_in_piece", out.deepestPiece);
  test::measured(name + "_still_from_frame", out.stillFrom);
  test::measured(name + "_volume_ratio", out.volumeRatio);
  test::measured(name + "_final_top_speed", out.finalTopSpeed);
  test::measured(name + "_pieces_on_the_floor", out.onTheFloor);
  test::measured(name + "_highest_piece_bottom", out.highestBottom);
  test::measured(name + "_big_pieces", out.bigPieces);
  test::measured(name + "_ball_like_piece_top", out.ballTop);
  return out;
}

void expectSound(const ImpactOutcome& o) {
  EXPECT_EQ(o.insideOut, 0u);
  EXPECT_EQ(o.unstable, "");
  EXPECT_LE(o.deepestCollider, o.thickness);
  EXPECT_LE(o.deepestPiece, o.thickness);
  EXPECT_NEAR(o.volumeRatio, 1.0, 0.05);
}

TEST(ImpactScenes, TheBarDroppedAcrossTheKnifeEdgeBreaksInTwo) {
  const ImpactOutcome o = runImpactScene("knife_edge");
  EXPECT_EQ(o.pieces, 2u);
  expectSound(o);
  EXPECT_GT(o.stillFrom, 0) << "still moving at the end";  // still, every vertex under 1 cm/s
  EXPECT_LE(o.stillFrom, 150);
}

TEST(ImpactScenes, TheBoardHitByTheBallBreaksUnderItAndTheBallGoesThrough) {
  const ImpactOutcome o = runImpactScene("plate_hit");
  // Two halves, the ball and a few chunks from under it (7 as shipped);
  // more than a dozen would be a shattering, not a break.
  EXPECT_GE(o.pieces, 4u);
  EXPECT_LE(o.pieces, 12u);
  expectSound(o);
  // Big pieces: the halves (0.013 and 0.012 m3 of the board's 0.03 as
  // shipped) and the whole ball (0.0042 m3, unbreakable).
  EXPECT_GE(o.bigPieces, 3u);
  EXPECT_NEAR(o.ballVolume, kBallVolume, 0.0002);  // the sphere's tets hold a little less
  // The ball went through the board: it ends below where the board was.
  EXPECT_LT(o.ballTop, 1.0);
  EXPECT_LT(o.finalTopSpeed, 0.1);
}

TEST(ImpactScenes, TheSlabDroppedOnThePostBreaksAndItsPiecesLand) {
  const ImpactOutcome o = runImpactScene("slab_drop");
  EXPECT_GE(o.pieces, 3u);  // four as shipped; it breaks into more than two halves
  EXPECT_LE(o.pieces, 8u);  // and does not shatter
  expectSound(o);
  // The pieces came down: at least two on the floor, and none left above
  // the post's top (0.8 m; one may stay caught on it, as one does here).
  EXPECT_GE(o.onTheFloor, 2u);
  EXPECT_LT(o.highestBottom, 0.8);
  // Nearly still: pieces resting on each other creep at a few cm/s
  // (docs/contact.md, "still wrong").
  EXPECT_LT(o.finalTopSpeed, 0.05);
}

}  // namespace
}  // namespace csmfrac
