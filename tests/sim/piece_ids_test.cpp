// Stable piece ids and the fracture events that give them (World::pieceIds,
// pieceHistory, pieceNumber, setFractureListener; FractureEvent::piece and
// newPieces): a piece keeps its id until it breaks, through cuts that do
// not separate it and through compactions, and its parts get new ids that
// name it as their parent.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "world/world_invariants.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

std::set<uint32_t> idsOf(const World& world) { return {world.pieceIds().begin(), world.pieceIds().end()}; }

// Rest volume of each piece, by stable id: a cut that does not break a
// piece and a compaction keep it exactly, whatever they renumber.
std::map<uint32_t, double> volumeById(const World& world) {
  std::map<uint32_t, double> out;
  const std::vector<uint32_t> ids = world.tetPieceIds();
  for (std::size_t t = 0; t < ids.size(); ++t)
    if (world.mesh().tetValid[t]) out[ids[t]] += world.mesh().tetRestVolume[t];
  return out;
}

// The id of the piece each vertex is in (kInvalidIndex for none).
std::vector<uint32_t> vertexIds(const World& world) {
  std::vector<uint32_t> out(world.vertexPieces().size(), kInvalidIndex);
  for (std::size_t v = 0; v < out.size(); ++v)
    if (world.vertexPieces()[v] != kInvalidIndex) out[v] = world.pieceIds()[world.vertexPieces()[v]];
  return out;
}

// Steps `world` through `steps`, asserting after each that every piece
// that did not break kept its id and its rest volume (to rounding) and, in
// a step without a compaction (which renumbers vertices), its vertices;
// and that every break named two or more parts as the history's children
// of the piece it cut. Returns the breaks and compactions.
std::pair<std::size_t, std::size_t> stepCheckingIds(World& world, int steps) {
  const InvariantBaseline baseline = invariantBaseline(world);
  std::size_t breaks = 0, compactions = 0;
  for (int i = 0; i < steps; ++i) {
    const std::map<uint32_t, double> before = volumeById(world);
    const std::vector<uint32_t> vertexBefore = vertexIds(world);
    const std::size_t logged = world.fractureLog().size();
    const uint64_t compacted = world.compactions();
    world.step();
    std::set<uint32_t> broken;
    for (std::size_t k = logged; k < world.fractureLog().size(); ++k) {
      const FractureEvent& e = world.fractureLog()[k];
      EXPECT_LT(e.piece, world.pieceHistory().size());
      if (e.newPieces.empty()) continue;
      ++breaks;
      broken.insert(e.piece);
      EXPECT_GE(e.newPieces.size(), 2u) << "step " << i;
      EXPECT_EQ(world.pieceHistory()[e.piece].brokenStep, int64_t(e.step));
      for (uint32_t child : e.newPieces) {
        EXPECT_EQ(world.pieceHistory()[child].parent, e.piece) << "step " << i;
        EXPECT_EQ(world.pieceHistory()[child].bornStep, int64_t(e.step));
      }
    }
    compactions += world.compactions() - compacted;
    if (world.compactions() == compacted) {
      const std::vector<uint32_t> vertexAfter = vertexIds(world);
      for (std::size_t v = 0; v < vertexBefore.size(); ++v) {
        if (vertexBefore[v] == kInvalidIndex || vertexAfter[v] == kInvalidIndex || broken.count(vertexBefore[v])) continue;
        EXPECT_EQ(vertexAfter[v], vertexBefore[v]) << "vertex " << v << " at step " << i;
      }
    }
    const std::map<uint32_t, double> after = volumeById(world);
    for (const auto& [id, volume] : before) {
      if (broken.count(id)) {
        EXPECT_FALSE(after.count(id)) << "piece " << id << " broke at step " << i << " but still has tets";
        continue;
      }
      EXPECT_TRUE(after.count(id)) << "piece " << id << " lost its id at step " << i;
      if (after.count(id)) {
        EXPECT_NEAR(after.at(id), volume, 1e-9 * volume) << "piece " << id << " at step " << i;
      }
    }
    EXPECT_EQ(brokenInvariant(world, baseline), "") << "step " << i;
    if (testing::Test::HasFailure()) break;
  }
  return {breaks, compactions};
}

TEST(PieceIds, AsBuiltThePiecesAreNumberedFromZeroWithNoParent) {
  World world = makeSceneWorld(loadScene(test::shippedScenePath("cube_pull")));
  ASSERT_EQ(world.pieceCount(), 1u);
  EXPECT_EQ(idsOf(world), std::set<uint32_t>{0});
  ASSERT_EQ(world.pieceHistory().size(), 1u);
  const PieceRecord& r = world.pieceHistory()[0];
  EXPECT_EQ(r.id, 0u);
  EXPECT_EQ(r.parent, kInvalidIndex);
  EXPECT_EQ(r.bornStep, -1);
  EXPECT_EQ(r.brokenStep, -1);
  EXPECT_EQ(world.pieceNumber(0), 0u);
  EXPECT_EQ(world.pieceNumber(1), kInvalidIndex);
  EXPECT_EQ(world.pieces()[0].id, 0u);
}

// cube_pull through its breaks and compactions (stepCheckingIds), with the
// listener hearing every event once, after its step. Without seating
// (fracture.seat=0) its cuts add enough tets for a compaction; seated, they
// add too few.
TEST(PieceIds, CubePullKeepsIdsUntilAPieceBreaksAndNamesTheParts) {
  Scene scene = loadScene(test::shippedScenePath("cube_pull"), {"fracture.seat=0"});
  World world = makeSceneWorld(scene);
  std::vector<FractureEvent> heard;
  uint64_t stepWhenHeard = 0;
  bool heardMidStep = false;
  world.setFractureListener([&](const FractureEvent& e) {
    heard.push_back(e);
    // The step is whole: its count has moved past the event's step.
    if (world.stepCount() != e.step + 1) heardMidStep = true;
    stepWhenHeard = world.stepCount();
  });
  const auto [breaks, compactionsSeen] = stepCheckingIds(world, scene.frames * scene.world.solver.substeps);
  EXPECT_FALSE(heardMidStep);
  EXPECT_EQ(stepWhenHeard, world.fractureLog().back().step + 1);
  ASSERT_EQ(heard.size(), world.fractureLog().size());
  for (std::size_t k = 0; k < heard.size(); ++k) {
    EXPECT_EQ(heard[k].step, world.fractureLog()[k].step);
    EXPECT_EQ(heard[k].newPieces, world.fractureLog()[k].newPieces);
  }
  // cube_pull: the slab tears off the top (one piece in two), then the
  // lower part breaks again (the thesis's re-fracture): 1 + 2 + 2 records.
  EXPECT_EQ(world.pieceCount(), 3u);
  EXPECT_EQ(breaks, 2u);
  EXPECT_EQ(world.pieceHistory().size(), 5u);
  EXPECT_GE(compactionsSeen, 1u) << "the ids are not tested through a compaction";
  // The surface carries the ids.
  std::set<uint32_t> surfaceIds(world.surface().piece.begin(), world.surface().piece.end());
  EXPECT_EQ(surfaceIds, idsOf(world));
  for (const PieceInfo& p : world.pieces()) EXPECT_EQ(world.pieceNumber(p.id), p.piece);
  const std::vector<uint32_t> tetIds = world.tetPieceIds();
  const std::set<uint32_t> ids = idsOf(world);
  for (std::size_t t = 0; t < tetIds.size(); ++t) {
    if (world.mesh().tetValid[t]) {
      EXPECT_TRUE(ids.count(tetIds[t])) << "tet " << t;
    }
  }
}

// Through a compaction each piece keeps its id on the same tets (by rest
// volume), and multi mode, which cuts several clusters a step, names the
// parts of every break it makes.
TEST(PieceIds, IdsHoldThroughCompactionsAndSeveralCutsAStep) {
  for (const char* mode : {"thesis", "multi"}) {
    SCOPED_TRACE(mode);
    Scene scene =
        loadScene(test::shippedScenePath("cube_pull"), {std::string("fracture.mode=") + mode, "fracture.seat=0"});
    World world = makeSceneWorld(scene);
    const auto [breaks, compactions] = stepCheckingIds(world, scene.frames * scene.world.solver.substeps);
    EXPECT_GE(breaks, 2u);
    EXPECT_GE(compactions, 1u);
    std::size_t parts = 0;
    for (const FractureEvent& e : world.fractureLog()) parts += e.newPieces.size();
    EXPECT_EQ(world.pieceHistory().size(), 1 + parts);
  }
}

// A listener may remove itself while it is called.
TEST(PieceIds, AListenerMayRemoveItself) {
  World world = makeSceneWorld(loadScene(test::shippedScenePath("single_tet")));
  int calls = 0;
  world.setFractureListener([&](const FractureEvent&) {
    ++calls;
    world.setFractureListener({});
  });
  for (int i = 0; i < 120; ++i) world.stepFrame();
  EXPECT_GE(world.fractureEvents(), 2u);
  EXPECT_EQ(calls, 1);
}

TEST(PieceIds, AnEmptyListenerIsRemoved) {
  World world = makeSceneWorld(loadScene(test::shippedScenePath("single_tet")));
  int calls = 0;
  world.setFractureListener([&](const FractureEvent&) { ++calls; });
  world.setFractureListener({});
  for (int i = 0; i < 60; ++i) world.stepFrame();
  EXPECT_GE(world.fractureEvents(), 1u);
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace csmfrac
