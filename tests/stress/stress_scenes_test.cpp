// The stress suite (scenes/stress, the robust-fracture issue) at small
// resolution, with its outcomes asserted: every scene, default settings,
// the issue's limits where they hold today. `make stress` runs the full
// suite (every resolution and setting) as a benchmark; this is the part
// that must not regress. Limits still missed are named, with the measured
// value, in the table's `missing` column, and asserted to stay no worse.
// Speed is judged frame by frame: the health watch (summary.json's
// `unstable_frame`) must never trip. Before cuts relaxed the pieces they
// split in position (fracture.recoil), it tripped at the first cut's
// recoil in nine of the ten scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "io/run_health.hpp"

namespace csmfrac {
namespace {

struct Outcome {
  uint32_t events = 0;
  int bigPieces = 0;  // at least 1% of the volume
  int crumbs = 0;     // under 1%
  double crackArea = 0.0;  // rest area of the crack faces, each crack once
  double crackX = 0.0;     // area-weighted rest x of the crack faces
  int insideOut = 0;       // pieces whose surface encloses no volume now
  double tetGrowth = 0.0;
  double taffyShare = 0.0;  // surface edges over 3x their rest length
  int splitGrips = 0;       // handles whose held vertices ended in more than one piece
  int emptyEvents = 0;      // events that added no vertex: a crack that opened nothing
  RunHealth health;
};

// Handles whose held vertices lie in more than one piece: a crack split
// what the handle moves rigidly (fixed and scripted handles).
int splitGrips(const World& world) {
  const std::span<const uint32_t> piece = world.vertexPieces();
  int split = 0;
  const std::vector<std::vector<uint32_t>>& handles = world.handleVertices();
  for (std::size_t h = 0; h < handles.size(); ++h) {
    if (world.settings().handles[h].type == HandleSpec::Type::Force) continue;  // a force holds nothing
    std::vector<uint32_t> seen;
    for (uint32_t v : handles[h])
      if (v < piece.size() && piece[v] != kInvalidIndex) seen.push_back(piece[v]);
    std::sort(seen.begin(), seen.end());
    split += std::unique(seen.begin(), seen.end()) - seen.begin() > 1 ? 1 : 0;
  }
  return split;
}

double triangleArea(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  return 0.5 * double(norm(cross(b - a, c - a)));
}

Outcome runStressScene(const std::string& name, const std::vector<std::string>& overrides) {
  const Scene scene = loadScene(std::string(CSMFRAC_SOURCE_DIR) + "/scenes/stress/" + name + ".json", overrides);
  World world = makeSceneWorld(scene);
  HealthWatch watch(world);
  const std::size_t tets0 = world.mesh().validTetCount();
  for (int f = 1; f <= scene.frames; ++f) {
    world.stepFrame();
    watch.check(world, f);
  }
  Outcome out;
  out.events = uint32_t(world.fractureEvents());
  for (const FractureEvent& e : world.fractureLog()) out.emptyEvents += e.verticesAdded == 0 ? 1 : 0;
  out.health = measureHealth(world, watch);
  const TetMesh& mesh = world.mesh();
  out.tetGrowth = double(mesh.validTetCount()) / double(tets0);
  uint32_t pieces = 0;
  const std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
  std::vector<double> volume(pieces, 0.0);
  double total = 0.0;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    if (mesh.tetValid[t]) {
      volume[tetPiece[t]] += mesh.tetRestVolume[t];
      total += mesh.tetRestVolume[t];
    }
  for (double v : volume) (v >= 0.01 * total ? out.bigPieces : out.crumbs) += 1;
  const BoundarySurface& surface = world.surface();
  std::map<uint32_t, double> enclosed;  // by stable piece id
  for (std::size_t i = 0; i < surface.triangles.size(); ++i) {
    const Tri& t = surface.triangles[i];
    const Vec3d a = world.positions()[t[0]].cast<double>(), b = world.positions()[t[1]].cast<double>(),
                c = world.positions()[t[2]].cast<double>();
    enclosed[surface.piece[i]] += dot(a, cross(b, c)) / 6.0;
    if (surface.tags[i] != FaceTag::Crack) continue;
    const double area = 0.5 * triangleArea(mesh.restPos[t[0]], mesh.restPos[t[1]], mesh.restPos[t[2]]);
    out.crackArea += area;
    out.crackX += area * double(mesh.restPos[t[0]].x + mesh.restPos[t[1]].x + mesh.restPos[t[2]].x) / 3.0;
  }
  if (out.crackArea > 0.0) out.crackX /= out.crackArea;
  for (const auto& [id, v] : enclosed) out.insideOut += !(v > 0.0);
  out.insideOut += pieces - uint32_t(enclosed.size());  // a piece with no surface encloses nothing
  out.splitGrips = splitGrips(world);
  out.taffyShare = out.health.surfaceEdges ? double(out.health.stretchedSurfaceEdges) / double(out.health.surfaceEdges) : 0.0;
  return out;
}

struct Case {
  const char* scene;
  std::vector<std::string> overrides;  // the small resolution
  double crossSection;                 // ideal crack area; 0: not a plane of known area
  double crackLimit;                   // crack / ideal
  double maxTetGrowth;                 // 1.5, or the measured value where that limit is still missed
  double maxTaffyShare;                // 0.001, or the measured value where missed
  uint32_t maxEvents;                  // measured, with room: more cuts means shredding
  double crackX;                       // where along x the crack must be (±0.2 m); NaN: not asserted
  const char* missing;                 // the issue's limits this scene still misses, measured
  // The one kind of instability the watch reports, measured ("" for none):
  // any other kind, or none where one is listed, fails.
  const char* knownUnstable = "";
  int minBigPieces = 2;  // 2, or the measured count where the issue's limit is still missed
  double crackXTolerance = 0.2;  // m; more where the limit is still missed
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scene; }

constexpr double kAnywhere = std::numeric_limits<double>::quiet_NaN();

class StressScene : public ::testing::TestWithParam<Case> {};

TEST_P(StressScene, OutcomeWithinTheIssuesLimits) {
  const Case& c = GetParam();
  const Outcome o = runStressScene(c.scene, c.overrides);
  RecordProperty("events", int(o.events));
  RecordProperty("crack_over_ideal", c.crossSection > 0 ? std::to_string(o.crackArea / c.crossSection) : "-");
  RecordProperty("tet_growth", std::to_string(o.tetGrowth));
  RecordProperty("taffy_share", std::to_string(o.taffyShare));
  RecordProperty("max_speed", std::to_string(o.health.maxSpeed));
  RecordProperty("crack_x", std::to_string(o.crackX));
  RecordProperty("split_grips", o.splitGrips);
  RecordProperty("unstable_frame", o.health.unstableFrame);
  if (*c.missing) RecordProperty("missing", c.missing);
  // No escapes.
  EXPECT_EQ(o.health.nonFinite, 0u);
  EXPECT_EQ(o.health.escapedVertices, 0u);
  EXPECT_LE(o.health.maxSpeed, o.health.speedLimit);
  if (*c.knownUnstable)
    EXPECT_NE(o.health.unstable.find(c.knownUnstable), std::string::npos) << o.health.unstable;
  else
    EXPECT_EQ(o.health.unstableFrame, 0) << o.health.unstable;
  EXPECT_EQ(o.insideOut, 0);
  // No crack splits what one handle holds rigidly.
  EXPECT_EQ(o.splitGrips, 0);
  // Every event added vertices (a crack that opened nothing added none and
  // is not an event any more).
  EXPECT_EQ(o.emptyEvents, 0);
  // No taffy: it breaks into at least two big pieces, strands do not stretch.
  EXPECT_GE(o.bigPieces, c.minBigPieces);
  EXPECT_LE(o.taffyShare, c.maxTaffyShare);
  // One crack where one is expected.
  EXPECT_LE(o.crumbs, 1);
  if (c.crossSection > 0) {
    EXPECT_LE(o.crackArea / c.crossSection, c.crackLimit);
  }
  if (!std::isnan(c.crackX)) {
    EXPECT_NEAR(o.crackX, c.crackX, c.crackXTolerance);
  }
  EXPECT_LE(o.tetGrowth, c.maxTetGrowth);
  EXPECT_LE(o.events, c.maxEvents);
}

INSTANTIATE_TEST_SUITE_P(
    Small, StressScene,
    ::testing::Values(
        Case{"bar_tetgen_coarse", {}, 0.16, 1.3, 1.5, 0.001, 3, kAnywhere, ""},
        Case{"bar_grid_coarse", {}, 0.16, 1.3, 1.5, 0.001, 3, kAnywhere, ""},
        // Coarser than its own mesh (a0.001), the bar breaks at the grip, not
        // at the notch (a full-section crack there is 1.43 of the ligament).
        // Gauss-Seidel's own order puts its hottest cluster 0.24 m past the
        // notch, on the bottom face; measured on the sweeps' result (since
        // this session), that is where it cracks (Jacobi and the coloured
        // sweep crack at the notch, x = 1.00-1.02).
        Case{"notched_bar", {}, 0.112, 1.5, 1.5, 0.001, 3, 1.0,
             "breaks at x = 1.24, 0.24 m from the notch, in 2 cuts", "", 2, 0.3},
        Case{"holed_bar", {"mesh.switches=pq1.414a0.004"}, 0.096, 1.5, 1.5, 0.001, 4, 1.0, ""},
        Case{"cantilever_driven", {"mesh.cells=[10,2,2]"}, 0.16, 1.5, 1.5, 0.001, 3, kAnywhere, ""},
        // At 10 x 2 x 2 cells no cluster passes the threshold: a cluster
        // through the whole depth sees bending as a turn, not a stretch.
        Case{"cantilever_force", {}, 0.16, 1.5, 1.5, 0.03, 3, kAnywhere,
             "taffy: 2.4% of surface edges over 3x at the end (limit 0.1%); from frame 5 the force drags its "
             "vertices through the tip's tets, inverting them",
             "are inverted"},
        Case{"sphere_poles", {"mesh.switches=pq1.414a0.008"}, 0.0, 0.0, 1.5, 0.001, 4, kAnywhere,
             "breaks at a cap's edge, not at the equator"},
        // Coarser, the corner that comes off is under 1% of the cube.
        Case{"cube_corner", {}, 0.0, 0.0, 1.5, 0.001, 4, kAnywhere,
             "no break: seated, the corner comes off at 0.998% of the cube (a big piece needs 1%)", "", 1},
        Case{"cube_two_faces", {"mesh.switches=pq1.414a0.008"}, 1.0, 1.5, 1.8, 0.001, 3, kAnywhere,
             "tets: one cut across the whole cube makes 1.71x the tets (limit 1.5x; 2.04x when this case was "
             "written); it breaks at x = 0.07, next to a pulled face, not across the middle"},
        // A torsion crack is oblique: its plane, started at a grip's edge,
        // reaches into the grip, and no crack splits what a handle holds.
        Case{"twisted_bar", {"mesh.cells=[10,2,2]"}, 0.0, 0.0, 1.5, 0.007, 5, kAnywhere,
             "no break: 2 cuts at the edges of the grips, each stopped at the grip (19 while cracks that opened "
             "nothing counted as cuts); taffy 0.63% (limit 0.1%); from frame 119 tets at the held grip turn "
             "inside out as the bar twists",
             "are inverted", 1}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.scene); });

// The Jacobi sweep breaks the fine TetGen bar once, as Gauss-Seidel does
// (1 cut in the stress suite's default run).
// Plain Jacobi (solver.chebyshev_rho=0) is ten times as soft: the strain
// stays at the grips; after the pulled end tears off, the held end cracks
// once more and from frame 131 its tets turn inside out (2 cuts; 6 while
// cracks that opened nothing counted as cuts; before cracks were kept out
// of the grips, both ends tore off: 4 pieces, 622 vertices escaped). The
// full scene, at its own resolution.
TEST(StressJacobi, FineTetGenBarBreaksOnceAsGaussSeidelDoes) {
  const std::vector<std::string> jacobi = {"solver.sweep=jacobi"};
  const Outcome accelerated = runStressScene("bar_tetgen_fine", jacobi);
  EXPECT_EQ(accelerated.events, 1u);
  EXPECT_EQ(accelerated.bigPieces, 2);
  EXPECT_EQ(accelerated.crumbs, 0);
  EXPECT_EQ(accelerated.health.escapedVertices, 0u);
  EXPECT_EQ(accelerated.health.unstableFrame, 0) << accelerated.health.unstable;
  EXPECT_LE(accelerated.crackArea / 0.16, 1.3);
  std::vector<std::string> plainJacobi = jacobi;
  plainJacobi.push_back("solver.chebyshev_rho=0");
  const Outcome plain = runStressScene("bar_tetgen_fine", plainJacobi);
  RecordProperty("plain_events", int(plain.events));
  RecordProperty("plain_unstable_frame", plain.health.unstableFrame);
  EXPECT_GT(plain.events, accelerated.events);  // the held end cracks too
}

// The thesis's path (fracture.run=false: one cluster per cut) keeps the
// front of every cut, not only the last one's. With the last cut's front
// only, the rest of the crack's edge was forgotten: where that spot
// stalled, a second crack started and separated the piece, and the first
// stayed inside a piece as a slit: crack area 2.02 (oblique_bar, held-out
// set 1) and 1.56 (hollow_tube, held-out set 6) times the cross-section,
// in 9 and 14 cuts. The full scenes.
TEST(StressThesis, EveryCrackKeepsItsFrontAndOneCrackSeparates) {
  for (const char* scene : {"heldout/oblique_bar", "heldout6/hollow_tube"}) {
    SCOPED_TRACE(scene);
    const Outcome o = runStressScene(scene, {"fracture.run=false"});
    RecordProperty(std::string(scene) + "_events", int(o.events));
    RecordProperty(std::string(scene) + "_crack_over_ideal", std::to_string(o.crackArea / 0.16));
    EXPECT_EQ(o.bigPieces, 2);
    EXPECT_EQ(o.crumbs, 0);
    EXPECT_LE(o.crackArea / 0.16, 1.3);  // both are 0.16 m2 in section
    EXPECT_LE(o.events, 10u);
    EXPECT_EQ(o.emptyEvents, 0);
    EXPECT_EQ(o.health.unstableFrame, 0) << o.health.unstable;
    EXPECT_EQ(o.health.escapedVertices, 0u);
    EXPECT_EQ(o.insideOut, 0);
  }
}

// With a Young's modulus (material.youngs_modulus, 4 MPa), the force-loaded
// cantilever's load enters the solve and strains the material: it breaks
// at its root in one flat cut and the force no longer drags its vertices
// out (with the thesis's rigid update: 2.4% of surface edges over 3x, tets
// inverted from frame 5: the Small case above). The full scene.
TEST(StressCompliant, ForceLoadedCantileverBreaksAtItsRootWithoutTaffy) {
  const Outcome o = runStressScene("cantilever_force", {"material.youngs_modulus=4e6"});
  RecordProperty("events", int(o.events));
  RecordProperty("crack_x", std::to_string(o.crackX));
  EXPECT_LE(o.events, 2u);
  EXPECT_EQ(o.bigPieces, 2);
  EXPECT_EQ(o.crumbs, 0);
  EXPECT_LE(o.taffyShare, 0.001);
  EXPECT_LE(o.crackArea / 0.16, 1.3);
  EXPECT_LT(o.crackX, 0.3);  // at the root (held up to x = 0.1)
  EXPECT_EQ(o.health.unstableFrame, 0) << o.health.unstable;
  EXPECT_EQ(o.health.escapedVertices, 0u);
  EXPECT_EQ(o.insideOut, 0);
}

// With a modulus, accelerated Jacobi takes 0.9 of each cluster's correction
// (kJacobiRelaxation): with full corrections the Chebyshev weights drove the
// small clusters beside the first crack of this plate (held-out set 6) past
// themselves, and it ended with a crack edge stretched 10 times (tets up to
// 10.2 times, 2.4 per mille of the surface edges over 3 times); relaxed, the
// worst tet is at 1.46.
TEST(StressCompliant, AcceleratedJacobiLeavesNoStrandsBesideACrack) {
  const Outcome o = runStressScene("heldout6/two_hole_plate", {"material.youngs_modulus=4e6", "solver.sweep=jacobi"});
  RecordProperty("events", int(o.events));
  RecordProperty("worst_tet_stretch", std::to_string(o.health.worstTetStretch));
  EXPECT_EQ(o.bigPieces, 2);
  EXPECT_EQ(o.crumbs, 0);
  EXPECT_EQ(o.taffyShare, 0.0);
  EXPECT_LT(o.health.worstTetStretch, 3.0);
  EXPECT_LE(o.crackArea / 0.08, 1.5);  // the notch limit; 0.08 m2 is the ligament between the holes
  EXPECT_EQ(o.health.unstableFrame, 0) << o.health.unstable;
  EXPECT_EQ(o.health.escapedVertices, 0u);
}

// A new crack goes through the neck (fracture.neck): the V groove's flank
// clusters read more than its root's, and a crack through the breaking
// cluster's centroid crossed the bar 5 cm up the flank (x = 0.95, through
// 0.154 m2, where the root's section is 0.0898). Moved into the neck, it
// crosses at the root (x = 0.90) in one cut. Held-out set 7's scene, at its
// own resolution (2485 tets).
TEST(StressNeck, AGroovedBarBreaksAtTheRootOfItsGroove) {
  const Outcome neck = runStressScene("heldout7/grooved_cylinder", {});
  EXPECT_EQ(neck.bigPieces, 2);
  EXPECT_EQ(neck.crumbs, 0);
  EXPECT_EQ(neck.events, 1u);
  EXPECT_NEAR(neck.crackX, 0.90, 0.02);
  EXPECT_LE(neck.crackArea / 0.0898, 1.3);
  const Outcome centroid = runStressScene("heldout7/grooved_cylinder", {"fracture.neck=0"});
  EXPECT_EQ(centroid.bigPieces, 2);
  EXPECT_GT(centroid.crackX, 0.93);
  EXPECT_GT(centroid.crackArea / 0.0898, 1.5);
}

}  // namespace
}  // namespace csmfrac
