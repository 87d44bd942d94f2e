// Cutting and separation: exact counts on single tets, and the mesh
// invariants (DESIGN.md §5) after many random cuts of cube494.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "csmfrac/mesh_io.hpp"
#include "fracture/compaction.hpp"
#include "fracture/cut_test_support.hpp"
#include "fracture/plane_cut.hpp"
#include "fracture/separation.hpp"
#include "fracture/small_pieces.hpp"
#include "mesh/pieces.hpp"
#include "mesh/face_key.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

using test::allValidTets;
using test::expectInvariants;
using test::tetsNear;

// Separates along `crack`, then checks the piece count and every invariant.
void separateAndExpect(TetMesh& mesh, const std::vector<Tri>& crack, uint32_t expectedPieces, double v0, double m0,
                       const std::string& label) {
  separateAlongCrack(mesh, crack);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, expectedPieces) << label;
  expectInvariants(mesh, v0, m0, 1000.0, label);
}

struct CutAndSplit {
  CutResult cut;
  SeparationResult sep;
};

CutAndSplit cutAll(TetMesh& mesh, const CutPlane& plane) {
  CutAndSplit r;
  r.cut = cutMesh(mesh, plane, allValidTets(mesh), CutOptions{});
  r.sep = separateAlongCrack(mesh, r.cut.crackFaces);
  return r;
}

TetMesh unitTet() {
  RawTetMesh raw;
  raw.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  raw.tets = {{0, 1, 2, 3}};
  return buildTetMesh(raw);
}

TEST(FractureCut, OneThreeSplitGivesFourTetsAndTwoPieces) {
  TetMesh mesh = unitTet();
  // x = 0.4 separates vertex 1 from the other three.
  CutAndSplit r = cutAll(mesh, {{0.4, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(r.cut.splitEdges, 3u);
  EXPECT_EQ(r.cut.newVertices.size(), 3u);
  EXPECT_EQ(mesh.validTetCount(), 4u);
  EXPECT_EQ(r.cut.crackFaces.size(), 1u);
  EXPECT_EQ(r.sep.copies.size(), 3u);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, 2u);
  expectInvariants(mesh, 1.0 / 6.0, 1.0 / 6.0, 1.0, "1|3");
  BoundarySurface s = extractBoundary(mesh);
  EXPECT_EQ(std::count(s.tags.begin(), s.tags.end(), FaceTag::Crack), 2);  // one crack face on each side
}

TEST(FractureCut, TwoTwoSplitGivesSixTetsAndTwoPieces) {
  TetMesh mesh = unitTet();
  // x + y = 0.5 puts vertices 0, 3 on one side and 1, 2 on the other.
  CutAndSplit r = cutAll(mesh, {{0.25, 0.25, 0}, normalized(Vec3d{1, 1, 0})});
  EXPECT_EQ(r.cut.splitEdges, 4u);
  EXPECT_EQ(mesh.validTetCount(), 6u);
  EXPECT_EQ(r.cut.crackFaces.size(), 2u);
  EXPECT_EQ(r.sep.copies.size(), 4u);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, 2u);
  expectInvariants(mesh, 1.0 / 6.0, 1.0 / 6.0, 1.0, "2|2");
}

TEST(FractureCut, PlanesThroughAVertexEdgeOrFaceSnapInsteadOfSlivers) {
  struct Case {
    const char* name;
    CutPlane plane;
    std::size_t splits, tets;
  };
  const Case cases[] = {
      // through vertex 0 and splitting the opposite edges: 2 crossing edges? x = y
      {"through vertex 0 and 3 (x = y)", {{0, 0, 0}, normalized(Vec3d{1, -1, 0})}, 1, 2},
      {"through a face (z = 0) does nothing", {{0, 0, 0}, {0, 0, 1}}, 0, 1},
      {"1e-12 off vertex 1 snaps to it", {{1 - 1e-12, 0, 0}, {1, 0, 0}}, 0, 1},
      {"1e-12 off the face snaps to it", {{0, 0, 1e-12}, {0, 0, 1}}, 0, 1},
  };
  for (const Case& k : cases) {
    TetMesh mesh = unitTet();
    CutResult cut = cutMesh(mesh, k.plane, allValidTets(mesh), CutOptions{});
    EXPECT_EQ(cut.splitEdges, k.splits) << k.name;
    EXPECT_EQ(mesh.validTetCount(), k.tets) << k.name;
    expectInvariants(mesh, 1.0 / 6.0, 1.0 / 6.0, 1.0, k.name);
  }
}

TEST(FractureCut, CrossingCutsRefractureSubTets) {
  TetMesh mesh = unitTet();
  cutAll(mesh, {{0.4, 0, 0}, {1, 0, 0}});
  cutAll(mesh, {{0, 0.3, 0}, {0, 1, 0}});
  cutAll(mesh, {{0, 0, 0.2}, normalized(Vec3d{0.3, 0.2, 1})});
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_GE(pieces, 4u);
  expectInvariants(mesh, 1.0 / 6.0, 1.0 / 6.0, 1.0, "three crossing cuts");
}

TEST(FractureCut, PartialCutKeepsOnePieceAndAClosedSurface) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  // Only the tets near one corner are cut: the crack ends inside the box.
  std::vector<uint32_t> region;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
    Vec3f c{};
    for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v] * 0.25f;
    if (c.x < 0.5f && c.z < 0.5f) region.push_back(t);
  }
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  CutResult cut = cutMesh(mesh, {{0, 0.55, 0}, {0, 1, 0}}, region, CutOptions{});
  SeparationResult sep = separateAlongCrack(mesh, cut.crackFaces);
  EXPECT_GT(cut.crackFaces.size(), 0u);
  EXPECT_GT(sep.copies.size(), 0u);
  uint32_t pieces = 0;
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, 1u);
  expectInvariants(mesh, v0, m0, 1000.0, "partial");

  // The same plane through the whole box separates it.
  CutAndSplit r = cutAll(mesh, {{0, 0.55, 0}, {0, 1, 0}});
  computePieces(mesh, &pieces);
  EXPECT_EQ(pieces, 2u);
  expectInvariants(mesh, v0, m0, 1000.0, "through");
}

// Piece labels after a cut, found from the separation's vertices only: a
// through cut makes a second label, a partial cut none, and the labels
// always give computePieces' partition.
TEST(FractureCut, PieceLabelsSplitLocallyAfterACut) {
  for (bool through : {false, true}) {
    TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
    std::vector<uint32_t> region;
    for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
      Vec3f c{};
      for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v] * 0.25f;
      if (through || (c.x < 0.5f && c.z < 0.5f)) region.push_back(t);
    }
    std::vector<uint32_t> label(mesh.vertexCount(), 0);  // one piece before
    uint32_t count = 1;
    CutResult cut = cutMesh(mesh, {{0, 0.55, 0}, {0, 1, 0}}, region, CutOptions{});
    SeparationResult sep = separateAlongCrack(mesh, cut.crackFaces);
    std::vector<uint32_t> seeds(sep.copies);
    seeds.insert(seeds.end(), sep.copyOf.begin(), sep.copyOf.end());
    splitPiecesAfterCut(mesh, buildVertexTets(mesh), seeds, 0, label, count);
    uint32_t pieces = 0;
    std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
    EXPECT_EQ(count, through ? 2u : 1u);
    EXPECT_EQ(count, pieces);
    std::vector<uint32_t> labelOfPiece(pieces, kInvalidIndex);
    for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
      if (!mesh.tetValid[t]) continue;
      for (uint32_t v : mesh.tets[t]) {
        if (labelOfPiece[tetPiece[t]] == kInvalidIndex) labelOfPiece[tetPiece[t]] = label[v];
        EXPECT_EQ(label[v], labelOfPiece[tetPiece[t]]) << (through ? "through" : "partial") << " vertex " << v;
      }
    }
  }
}

// The fallback crack: each tet goes to the side its centroid is on. On a
// 4x4x4 grid, y = 0.52 meets no grid face, and the tets split exactly along
// the grid plane y = 0.5 below it: 16 squares, 2 triangles each.
TEST(FractureCut, CrackAlongFacesFollowsTheNearestGridPlane) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  const std::size_t tets = mesh.validTetCount(), vertices = mesh.vertexCount();
  std::vector<Tri> crack = crackAlongFaces(mesh, {{0, 0.52, 0}, {0, 1, 0}}, allValidTets(mesh));
  EXPECT_EQ(crack.size(), 32u);
  for (const Tri& f : crack)
    for (uint32_t v : f) EXPECT_FLOAT_EQ(mesh.restPos[v].y, 0.5f);
  EXPECT_EQ(mesh.validTetCount(), tets);  // nothing is cut
  EXPECT_EQ(mesh.vertexCount(), vertices);
  separateAndExpect(mesh, crack, 2, v0, m0, "along faces");
  // Once separated there is nothing left to crack there.
  EXPECT_TRUE(crackAlongFaces(mesh, {{0, 0.52, 0}, {0, 1, 0}}, allValidTets(mesh)).empty());
}

TEST(FractureCut, CrackAlongFacesOnATiltedPlaneGivesAClosedStaircase) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::vector<Tri> crack = crackAlongFaces(mesh, {{0.5, 0.5, 0.5}, normalized(Vec3d{0.3, 1, 0.2})}, allValidTets(mesh));
  EXPECT_GT(crack.size(), 32u);  // a staircase has more faces than the flat plane
  separateAndExpect(mesh, crack, 2, v0, m0, "tilted staircase");
}

// Faces given back are plain faces again: the same crack can follow them later.
TEST(FractureCut, FacesGivenBackCanCrackAgain) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const CutPlane plane{{0, 0.52, 0}, {0, 1, 0}};
  std::vector<Tri> crack = crackAlongFaces(mesh, plane, allValidTets(mesh));
  ASSERT_EQ(crack.size(), 32u);
  EXPECT_EQ(keepCrumbsJoined(mesh, buildVertexTets(mesh), crack, 1e9), 32u);  // everything is a crumb
  EXPECT_TRUE(crack.empty());
  for (uint32_t t = 0; t < mesh.tetCount(); ++t)
    for (FaceTag tag : mesh.faceTag[t]) EXPECT_EQ(tag, FaceTag::Surface) << "tet " << t;
  EXPECT_EQ(crackAlongFaces(mesh, plane, allValidTets(mesh)).size(), 32u);
}

// Crumbs: the crack faces around one tet would cut it off alone; they are
// given back, while a crack between two big sides is kept whole.
TEST(FractureCut, CrumbsStayJoinedAndBigSidesSeparate) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 4, 4, 4);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::vector<Tri> plane = crackAlongFaces(mesh, {{0, 0.52, 0}, {0, 1, 0}}, allValidTets(mesh));
  ASSERT_EQ(plane.size(), 32u);
  // An interior tet far from the plane (its centroid near (0.4, 0.15, 0.4)).
  uint32_t lone = kInvalidIndex;
  for (uint32_t t = 0; t < mesh.tetCount() && lone == kInvalidIndex; ++t) {
    Vec3f c{};
    for (uint32_t v : mesh.tets[t]) c += mesh.restPos[v] * 0.25f;
    if (c.y < 0.2f && c.x > 0.3f && c.x < 0.45f && c.z > 0.3f && c.z < 0.45f) lone = t;
  }
  ASSERT_NE(lone, kInvalidIndex);
  std::vector<Tri> crack = plane;
  for (const auto& fi : kTetFaces) {
    FaceKey k = sortedFaceKey(mesh.tets[lone][fi[0]], mesh.tets[lone][fi[1]], mesh.tets[lone][fi[2]]);
    crack.push_back({k.a, k.b, k.c});
  }
  std::sort(crack.begin(), crack.end());
  const Csr vertexTets = buildVertexTets(mesh);
  const double tetVolume = mesh.tetRestVolume[lone];

  std::vector<Tri> allowed = crack;
  EXPECT_EQ(keepCrumbsJoined(mesh, vertexTets, allowed, 0.0), 0u);  // 0: any piece may be cut off
  EXPECT_EQ(allowed.size(), 36u);

  EXPECT_EQ(keepCrumbsJoined(mesh, vertexTets, crack, 2.0 * tetVolume), 4u);
  EXPECT_EQ(crack, plane);
  for (FaceTag tag : mesh.faceTag[lone]) EXPECT_EQ(tag, FaceTag::Surface);
  separateAndExpect(mesh, crack, 2, v0, m0, "crumb kept");
}

TEST(FractureCut, RandomPlanesOnCube494KeepEveryInvariant) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  TetMesh mesh = buildTetMesh(readTetGen(test::cube494Path()), 1000.0);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::mt19937 rng(2019);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    Vec3d point{u(rng), u(rng), u(rng)};
    Vec3d normal = normalized(Vec3d{g(rng), g(rng), g(rng)});
    // Region: the tets within 0.15 of the point, about a cluster and its neighbours.
    const std::vector<uint32_t> region = tetsNear(mesh, point, 0.15);
    CutResult cut = cutMesh(mesh, {point, normal}, region, CutOptions{});
    separateAlongCrack(mesh, cut.crackFaces);
    expectInvariants(mesh, v0, m0, 1000.0, "cut " + std::to_string(k));
    if (k % 20 == 19) {
      const std::size_t validTets = mesh.validTetCount(), validVertices = mesh.validVertexCount();
      uint32_t piecesBefore = 0;
      computePieces(mesh, &piecesBefore);
      CompactionMap map = compactMesh(mesh);
      EXPECT_EQ(mesh.tetCount(), validTets);
      EXPECT_EQ(mesh.vertexCount(), validVertices);
      EXPECT_EQ(map.tet.size() - std::count(map.tet.begin(), map.tet.end(), kInvalidIndex), validTets);
      uint32_t piecesAfter = 0;
      computePieces(mesh, &piecesAfter);
      EXPECT_EQ(piecesAfter, piecesBefore);
      expectInvariants(mesh, v0, m0, 1000.0, "compaction after cut " + std::to_string(k));
    }
    if (HasFailure()) break;
  }
}

// The world's pipeline (plane cut, faces where the plane cuts nothing,
// crumbs kept joined, separation) on 100 random regions and planes: every
// invariant holds after each cut, and no piece ever gets smaller than the
// crumb volume.
TEST(FractureCut, RandomWorldStyleCutsLeaveNoCrumbs) {
  if (!test::hasCube494()) GTEST_SKIP() << "data/cube494.node missing";
  TetMesh mesh = buildTetMesh(readTetGen(test::cube494Path()), 1000.0);
  const double v0 = totalRestVolume(mesh), m0 = totalMass(mesh);
  std::vector<double> volumes;
  for (uint32_t t = 0; t < mesh.tetCount(); ++t) volumes.push_back(mesh.tetRestVolume[t]);
  std::nth_element(volumes.begin(), volumes.begin() + long(volumes.size() / 2), volumes.end());
  const double minVolume = 2.0 * volumes[volumes.size() / 2];
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  std::size_t crumbFaces = 0, alongFaces = 0;
  for (int k = 0; k < 100; ++k) {
    // Crossing cracks in the middle block make crumbs between them.
    Vec3d point{0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng), 0.2 + 0.6 * u(rng)};
    Vec3d normal = normalized(Vec3d{g(rng), g(rng), g(rng)});
    const std::vector<uint32_t> region = tetsNear(mesh, point, 0.12);
    CutResult cut = cutMesh(mesh, {point, normal}, region, CutOptions{});
    if (cut.crackFaces.empty()) {
      cut.crackFaces = crackAlongFaces(mesh, {point, normal}, region);
      alongFaces += !cut.crackFaces.empty();
    }
    crumbFaces += keepCrumbsJoined(mesh, buildVertexTets(mesh), cut.crackFaces, minVolume);
    separateAlongCrack(mesh, cut.crackFaces);
    const std::string label = "cut " + std::to_string(k);
    expectInvariants(mesh, v0, m0, 1000.0, label);
    uint32_t pieces = 0;
    std::vector<uint32_t> tetPiece = computePieces(mesh, &pieces);
    std::vector<double> pieceVolume(pieces, 0.0);
    for (uint32_t t = 0; t < mesh.tetCount(); ++t)
      if (mesh.tetValid[t]) pieceVolume[tetPiece[t]] += mesh.tetRestVolume[t];
    for (double v : pieceVolume) EXPECT_GE(v, minVolume) << label;
    if (HasFailure()) break;
  }
  test::measured("crumb_faces_given_back", double(crumbFaces));
  test::measured("tets_at_end", double(mesh.validTetCount()));
  test::measured("cuts_along_faces", double(alongFaces));
  EXPECT_GT(crumbFaces, 0u);  // the random cuts do make crumbs, and they were kept joined
}

}  // namespace
}  // namespace csmfrac
