// Fracture inside a running world: the shipped thesis scenes break, keep
// their invariants, and give the same result every time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <span>
#include <string>

#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "world/world_internal.hpp"
#include "world/world_invariants.hpp"
#include "test_meshes.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

World sceneWorld(const std::string& name, int frames, const std::vector<std::string>& overrides = {}) {
  Scene scene = loadScene(test::shippedScenePath(name), overrides);
  World world = makeSceneWorld(scene);
  for (int i = 0; i < frames * scene.world.solver.substeps; ++i) world.step();
  return world;
}

// Volume and mass conserved, every tet positive, each piece closed, and no cluster has members
// in two pieces (clusters are rebuilt from connectivity after every cut): brokenInvariant, which
// the soak run (bench/soak.cpp) holds its long runs to as well. And every logged event opened a
// crack: it added vertices (a crack that copies none opens nothing and is not an event).
void expectWorldInvariants(const World& world, double volume0, double mass0) {
  EXPECT_EQ(brokenInvariant(world, {volume0, mass0}), "");
  for (const FractureEvent& e : world.fractureLog()) EXPECT_GT(e.verticesAdded, 0u) << "event at step " << e.step;
}

// Thesis §7.1.1: the tet breaks across, then the lower piece breaks again
// when one base corner is dragged sideways (re-fracture of the cut tets).
TEST(FractureWorld, SingleTetBreaksAndAPieceBreaksAgain) {
  World world = sceneWorld("single_tet", 60);
  EXPECT_EQ(world.fractureEvents(), 1u);
  EXPECT_EQ(world.pieceCount(), 2u);
  for (int i = 0; i < 90; ++i) world.step();
  EXPECT_EQ(world.fractureEvents(), 2u);
  EXPECT_EQ(world.pieceCount(), 3u);
  const double volume0 = std::sqrt(2.0) / 12.0;  // regular tet, edge 1
  expectWorldInvariants(world, volume0, 1000.0 * volume0);
  const BoundarySurface& s = world.surface();
  EXPECT_GT(std::count(s.tags.begin(), s.tags.end(), FaceTag::Crack), 0);
}

// Rest volumes of the pieces, largest first.
std::vector<double> pieceVolumes(const World& world) {
  uint32_t pieces = 0;
  std::vector<uint32_t> tetPiece = computePieces(world.mesh(), &pieces);
  std::vector<double> volume(pieces, 0.0);
  for (uint32_t t = 0; t < world.mesh().tetCount(); ++t)
    if (world.mesh().tetValid[t]) volume[tetPiece[t]] += world.mesh().tetRestVolume[t];
  std::sort(volume.rbegin(), volume.rend());
  return volume;
}

float fastestSpeed(const World& world) {
  float fastest = 0.0f;
  for (std::size_t v = 0; v < world.mesh().vertexCount(); ++v)
    if (world.mesh().vertexValid[v]) fastest = std::max(fastest, norm(world.velocities()[v]));
  return fastest;
}

// Thesis §7.1.2, first part: cube494 pulled down tears below the fixed top
// face. The crack runs across the cube in one cut (one cluster's cut and
// the clusters it runs through), and the slab above it is a real slab.
TEST(FractureWorld, CubePullTearsAcrossInOneCut) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 80);
  EXPECT_EQ(world.fractureEvents(), 1u);
  EXPECT_EQ(world.pieceCount(), 2u);
  std::vector<double> volume = pieceVolumes(world);
  ASSERT_EQ(volume.size(), 2u);
  EXPECT_GT(volume[1], 0.05);  // a real slab, not a sliver
  EXPECT_LT(volume[1], 0.10);
  expectWorldInvariants(world, 1.0, 1000.0);
  EXPECT_LT(fastestSpeed(world), 100.0f);
}

// Without the running crack (one cluster per step, as in the thesis) the
// same tear takes many more cuts, and in 80 frames it has not gone through.
TEST(FractureWorld, WithoutTheRunningCrackTheTearTakesManyCuts) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 80, {"fracture.run=false"});
  EXPECT_GT(world.fractureEvents(), 10u);
  expectWorldInvariants(world, 1.0, 1000.0);
}

// cube_pull's end (thesis §7.1.2): three pieces, the two halves of the
// lower block and the top slab, with every invariant.
void expectSlabAndTwoHalves(const World& world) {
  EXPECT_EQ(world.pieceCount(), 3u);
  std::vector<double> volume = pieceVolumes(world);
  ASSERT_EQ(volume.size(), 3u);
  EXPECT_GT(volume[0], 0.4);  // the halves
  EXPECT_GT(volume[1], 0.4);
  EXPECT_GT(volume[2], 0.05);  // the top slab
  expectWorldInvariants(world, 1.0, 1000.0);
}

// The thesis's path (one cluster per step, no running crack) separates
// too: its front breaks once stretched across the crack past the running
// threshold, so the tear and the sideways split finish, in 38 cuts, with
// the same three pieces as the running crack. (Before: 145+ cuts, one
// piece, vertices at 1800 m/s; 34 cuts before seating, 45 before the
// Gauss-Seidel stretch was measured on the sweeps' result, 35 before a
// crack that opens nothing stopped counting as a cut, 34 before every
// crack kept its front.)
TEST(FractureWorld, ThesisPathSeparatesTheSamePieces) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 300, {"fracture.run=false"});
  EXPECT_EQ(world.fractureEvents(), 38u);
  expectSlabAndTwoHalves(world);
  EXPECT_LT(fastestSpeed(world), 10.0f);  // measured 3.9 m/s
}

// Thesis §7.1.2 in full: after the tear the right handle pulls the lower
// piece sideways and it breaks again, into a left and a right half: three
// pieces, the top slab and the two halves, in 3 cuts. (Before cracks kept
// to their plane it took 79 cuts and left a fourth, small chunk, with
// 1082 tets inverted and edges stretched 1000x at the end; before seating,
// 6 cuts that doubled the tets, 1944 -> 3973, and needed a compaction.)
TEST(FractureWorld, CubePullLowerPieceBreaksAgain) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 300);
  EXPECT_EQ(world.fractureEvents(), 3u);
  expectSlabAndTwoHalves(world);
  EXPECT_LE(world.mesh().tetCount(), 3 * world.mesh().validTetCount());  // dead tets do not pile up
  EXPECT_LE(world.mesh().validTetCount(), 1.5 * 1944);  // the tet growth limit; measured 2739
  EXPECT_LT(fastestSpeed(world), 15.0f);  // measured 10.1 m/s; the handles move at 0.4
  EXPECT_LT(test::maxEdgeStrain(world.mesh(), world.positions()), 2.0);  // no strand stretched past 3x
}

// Thesis §7.1.3: pulled at the right face while the left is held, then up.
// The thesis left the pieces joined by a cluster; here the cube comes off
// the held face completely, in one cut along the grip's face: the cube and
// the held plate (measured 0.969, 0.031). Before the copies of the grip's
// face vertices were released on the cube's side it took 5 cuts and left
// a 0.4% crumb at the plate's foot (3 before seating, 2 before the stretch
// was measured on the sweeps' result).
TEST(FractureWorld, CubePullSideSeparatesCompletely) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull_side", 300);
  EXPECT_EQ(world.fractureEvents(), 1u);
  EXPECT_EQ(world.pieceCount(), 2u);
  std::vector<double> volume = pieceVolumes(world);
  ASSERT_EQ(volume.size(), 2u);
  EXPECT_GT(volume[0], 0.9);    // the cube, free of the held face
  EXPECT_GT(volume[1], 0.02);   // the held plate
  // The big piece holds no vertex of the fixed handle any more.
  uint32_t pieces = 0;
  std::vector<uint32_t> tetPiece = computePieces(world.mesh(), &pieces);
  std::vector<double> byPiece(pieces, 0.0);
  for (uint32_t t = 0; t < world.mesh().tetCount(); ++t)
    if (world.mesh().tetValid[t]) byPiece[tetPiece[t]] += world.mesh().tetRestVolume[t];
  const uint32_t big = uint32_t(std::max_element(byPiece.begin(), byPiece.end()) - byPiece.begin());
  std::vector<uint8_t> heldPiece(pieces, 0);
  for (uint32_t t = 0; t < world.mesh().tetCount(); ++t) {
    if (!world.mesh().tetValid[t]) continue;
    for (uint32_t v : world.mesh().tets[t])
      if (std::binary_search(world.handleVertices()[0].begin(), world.handleVertices()[0].end(), v))
        heldPiece[tetPiece[t]] = 1;
  }
  EXPECT_EQ(heldPiece[big], 0);
  expectWorldInvariants(world, 1.0, 1000.0);
  EXPECT_LT(fastestSpeed(world), 100.0f);
}

// The first crack of cube_pull_side runs along the held plate's face, with
// the face's held vertices on the plane. Their copies on the cube's side
// are let go by the handle in the same cut (only the plate's side has
// held vertices off the crack), so right after it every vertex the fixed
// handle holds is in one piece, and the cube is free. (Before, the copies
// stayed held on both sides: the cube hung on the plate by them and tore
// four more times beside it.)
TEST(FractureWorld, ACrackAlongAGripFaceLeavesTheGripOnOneSide) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull_side", 0);
  while (world.fractureEvents() == 0 && world.stepCount() < 3000) world.step();
  ASSERT_EQ(world.fractureEvents(), 1u);
  EXPECT_EQ(world.pieceCount(), 2u);
  const std::span<const uint32_t> piece = world.vertexPieces();
  for (std::size_t h = 0; h < world.handleVertices().size(); ++h) {
    std::vector<uint32_t> seen;
    for (uint32_t v : world.handleVertices()[h])
      if (world.mesh().vertexValid[v]) seen.push_back(piece[v]);
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    EXPECT_EQ(seen.size(), 1u) << "handle " << h << " holds vertices of " << seen.size() << " pieces";
  }
}

// How far the fastest vertex of cube_pull gets over the speed
// limit in its first `frames` frames: 3 x the handle's speed (0.4 m/s) plus
// g t (the robust-fracture issue's "no escapes"); negative: under it.
double worstSpeedOverLimit(const std::vector<std::string>& overrides, int frames) {
  Scene scene = loadScene(test::shippedScenePath("cube_pull"), overrides);
  World world = makeSceneWorld(scene);
  double worst = -1e300;
  for (int f = 1; f <= frames; ++f) {
    world.stepFrame();
    double top = 0.0;
    const std::span<const Vec3f> vel = world.velocities();
    for (std::size_t v = 0; v < vel.size(); ++v)
      if (world.mesh().vertexValid[v]) top = std::max(top, double(norm(vel[v])));
    worst = std::max(worst, top - (3.0 * 0.4 + 9.81 * world.time()));
  }
  return worst;
}

// The first cut (frame 17) frees the lower block from the held top. With
// the thesis's integration (recoil 1) the strain it releases becomes speed
// in one step: vertices under the top flap at 6-7 m/s. By default
// (recoil 0) the split pieces relax in position, and no vertex moves
// faster than the loads and gravity explain.
TEST(FractureWorld, ACutRelaxesThePiecesItSplitsInsteadOfLaunchingThem) {
  if (!test::hasCube494()) GTEST_SKIP() << test::cube494Path() << " not present";
  const double relaxed = worstSpeedOverLimit({}, 60);
  const double launched = worstSpeedOverLimit({"fracture.recoil=1"}, 60);
  test::measured("top speed over the limit, recoil 0 (m/s)", relaxed);
  test::measured("top speed over the limit, recoil 1 (m/s)", launched);
  EXPECT_LT(relaxed, 0.0);
  EXPECT_GT(launched, 1.0);
}

// The coloured Gauss-Seidel sweep follows the cuts with its colouring
// (the clusters rebuilt by a cut are recoloured) and keeps every
// invariant. It sweeps in another order than Gauss-Seidel, yet breaks the
// cube the same way: the slab and two halves, in 3 cuts, as Gauss-Seidel
// does (16 while a crack along a grip's face left the grip's copies held
// on the far side as well, 4 before the stretch was measured on the
// sweeps' result, 5 before seating; before cracks kept to their plane: 128
// cuts, and the lower piece did not split).
TEST(FractureWorld, ColoredGaussSeidelTearsCubePullAndKeepsInvariants) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 300, {"solver.sweep=gauss_seidel_colored", "solver.threads=2"});
  EXPECT_EQ(world.fractureEvents(), 3u);
  expectSlabAndTwoHalves(world);
  EXPECT_LT(fastestSpeed(world), 100.0f);
}

// Multi mode: several well-separated cuts per step, each measured again on
// the current mesh before it is made; every invariant still holds. (The
// running crack is off here: it would take the neighbours into one cut.)
TEST(FractureWorld, MultiModeCutsSeveralPerStepAndKeepsInvariants) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World world = sceneWorld("cube_pull", 40, {"fracture.mode=multi", "fracture.max_per_step=4", "fracture.run=false"});
  std::map<uint64_t, int> perStep;
  for (const FractureEvent& e : world.fractureLog()) ++perStep[e.step];
  int most = 0;
  for (const auto& [step, count] : perStep) most = std::max(most, count);
  EXPECT_GT(most, 1);
  EXPECT_LE(most, 4);
  expectWorldInvariants(world, 1.0, 1000.0);
}

// After each cut a world rebuilds only the clusters near it (and the
// masses of the vertices whose tets changed; with Jacobi weights also the
// clusters around a changed count, and the gather rows). What it holds must
// be exactly what a rebuild of everything gives: the same clusters, the
// same members, weights, rest offsets and Aqq^-1, the same masses and the
// same gather order, bit for bit.
void expectClustersAsIfRebuilt(const World& world, WeightMode mode, const std::string& label) {
  TetMesh mesh = world.mesh();
  const std::vector<float> masses = mesh.mass;
  const std::vector<uint8_t> valid = mesh.vertexValid;
  computeRestVolumesAndMasses(mesh, 1000.0);
  EXPECT_EQ(std::memcmp(masses.data(), mesh.mass.data(), masses.size() * sizeof(float)), 0) << label;
  EXPECT_EQ(valid, mesh.vertexValid) << label;

  const ClusterSet full = buildClusters(mesh, buildOneRing(mesh, buildVertexTets(mesh)), mode);
  const ClusterSet& local = clusterSetOf(world);
  EXPECT_EQ(local.validCount(), full.validCount()) << label;
  for (uint32_t k = 0; k < full.size(); ++k) {
    const uint32_t v = full.centerVertex[k];
    ASSERT_LT(v, local.clusterOfVertex.size());
    const uint32_t l = local.clusterOfVertex[v];
    ASSERT_NE(l, kInvalidIndex) << label << ": vertex " << v << " has no cluster";
    ASSERT_TRUE(local.valid[l]);
    ASSERT_EQ(local.offsets[l + 1] - local.offsets[l], full.offsets[k + 1] - full.offsets[k]) << "vertex " << v;
    for (uint32_t i = 0; i < full.offsets[k + 1] - full.offsets[k]; ++i) {
      const uint32_t a = full.offsets[k] + i, b = local.offsets[l] + i;
      EXPECT_EQ(full.memberVertex[a], local.memberVertex[b]);
      EXPECT_EQ(full.memberWeight[a], local.memberWeight[b]) << label << ": cluster of " << v;
      EXPECT_EQ(full.memberRestOffset[a], local.memberRestOffset[b]);
    }
    EXPECT_EQ(full.invAqq[k], local.invAqq[l]) << label << ": vertex " << v;
    EXPECT_EQ(full.restCentroid[k], local.restCentroid[l]) << label << ": vertex " << v;
    EXPECT_EQ(full.invTotalWeight[k], local.invTotalWeight[l]) << label << ": vertex " << v;
    if (::testing::Test::HasFailure()) return;
  }
  // The gather (Jacobi's; the GPU's damping after either sweep): per
  // vertex, the clusters (by centre) whose slots it reads, in order.
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    std::vector<uint32_t> a, b;
    for (const uint32_t* s = full.vertexSlots.begin(v); s != full.vertexSlots.end(v); ++s)
      a.push_back(full.centerVertex[full.memberCluster[*s]]);
    for (const uint32_t* s = local.vertexSlots.begin(v); s != local.vertexSlots.end(v); ++s) {
      EXPECT_EQ(local.memberVertex[*s], v);
      EXPECT_TRUE(local.valid[local.memberCluster[*s]]);
      b.push_back(local.centerVertex[local.memberCluster[*s]]);
    }
    EXPECT_EQ(a, b) << label << ": gather row of vertex " << v;
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(FractureWorld, LocalRebuildsEqualAFullRebuild) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  for (int frames : {30, 160}) {
    World world = sceneWorld("cube_pull", frames);
    ASSERT_GT(world.fractureEvents(), 0u);
    expectClustersAsIfRebuilt(world, WeightMode::Mass, "Gauss-Seidel, " + std::to_string(frames) + " frames");
  }
  for (int frames : {60, 300}) {  // Jacobi's cube tears later
    World jacobi = sceneWorld("cube_pull", frames, {"solver.sweep=jacobi"});
    ASSERT_GT(jacobi.fractureEvents(), 0u) << frames;
    expectClustersAsIfRebuilt(jacobi, WeightMode::MassOverClusterCount, "Jacobi, " + std::to_string(frames) + " frames");
  }
}

// test::cube494PullSettings (for tests and tools that build the scene in
// code) is the shipped scene: the same handles select the same vertices,
// and 20 frames, through the first tear, end in the same bits.
TEST(FractureWorld, Cube494PullBuilderIsTheShippedScene) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World shipped = makeSceneWorld(loadScene(test::shippedScenePath("cube_pull")));
  World built(buildTetMesh(readTetGen(test::cube494Path()), 1000.0), test::cube494PullSettings());
  EXPECT_EQ(shipped.handleVertices(), built.handleVertices());
  for (int i = 0; i < 20; ++i) {
    shipped.stepFrame();
    built.stepFrame();
  }
  EXPECT_EQ(shipped.fractureEvents(), 1u);
  EXPECT_EQ(built.fractureEvents(), 1u);
  EXPECT_EQ(shipped.stateHash(), built.stateHash());
}

TEST(FractureWorld, SameSceneTwiceGivesTheSameBits) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  World a = sceneWorld("cube_pull", 40);
  World b = sceneWorld("cube_pull", 40);
  ASSERT_EQ(a.positions().size(), b.positions().size());
  EXPECT_EQ(std::memcmp(a.positions().data(), b.positions().data(), a.positions().size_bytes()), 0);
  EXPECT_EQ(a.fractureEvents(), b.fractureEvents());
}

}  // namespace
}  // namespace csmfrac
