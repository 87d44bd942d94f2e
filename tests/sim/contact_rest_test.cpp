// Which pieces the contact solve hits (src/sim/contact_rest.hpp): only a
// hit piece reads the stretch the solve leaves; a piece lying still in
// another keeps the sweeps'.
#include <gtest/gtest.h>

#include <vector>

#include "csmfrac/generators.hpp"
#include "sim/contact_rest.hpp"

namespace csmfrac {
namespace {

// Two unit grid cubes side by side (pieces 0 and 1 by x), at rest, with
// one pair: a vertex of piece 0 a centimetre inside piece 1.
struct TwoPieces {
  TetMesh mesh = buildTetMesh(makeGridBox({0, 0, 0}, {2, 1, 1}, 2, 1, 1), 1000.0);
  std::vector<uint32_t> piece, members;
  std::vector<Vec3f> velocity;
  std::vector<uint8_t> moved{0, 0};
  std::vector<PiecePair> pairs;
  std::vector<VertexContact> contacts;
  TwoPieces() {
    for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
      piece.push_back(mesh.restPos[v].x < 0.5f ? 0u : 1u);
      members.push_back(v);
    }
    velocity.assign(mesh.vertexCount(), Vec3f{});
    PiecePair c;
    c.vertex = 0;
    c.triangle = {mesh.vertexCount() - 1, mesh.vertexCount() - 2, mesh.vertexCount() - 3};
    c.weight = {1.0f / 3, 1.0f / 3, 1.0f / 3};
    c.normal = {-1, 0, 0};
    c.depth = 0.01f;
    pairs.push_back(c);
  }
  std::vector<uint8_t> hit(float restingSpeed = 0.16f) {
    const ContactRestInput in{mesh, piece, 2, members, pairs, contacts, moved, velocity, 0.0025f, restingSpeed};
    ContactRestScratch scratch;
    std::vector<uint8_t> out;
    markHitPieces(in, scratch, out);
    return out;
  }
};

TEST(ContactRest, PiecesLyingStillInEachOtherAreNotHit) {
  TwoPieces t;
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{0, 0}));
  // Moving together (a ball pushing a slab that bends away) is no rest.
  for (Vec3f& v : t.velocity) v = {0, -3, 0};
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{1, 1}));
}

TEST(ContactRest, PiecesMovingAgainstEachOtherFasterThanGravityInAStepAreHit) {
  TwoPieces t;
  for (uint32_t v = 0; v < t.mesh.vertexCount(); ++v)
    if (t.piece[v] == 0) t.velocity[v] = {0.2f, 0, 0};  // 0.2 m/s, over |g| dt at 60 Hz
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(t.hit(0.25f), (std::vector<uint8_t>{0, 0}));  // under it at a longer step
  // Sliding past each other (along the pair's surface) is not resting either.
  for (uint32_t v = 0; v < t.mesh.vertexCount(); ++v)
    if (t.piece[v] == 0) t.velocity[v] = {0, 0, 0.2f};
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{1, 1}));
  // A pair within the tolerance is no hit, however fast.
  t.pairs[0].depth = 0.002f;
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{0, 0}));
}

TEST(ContactRest, AColliderHitsWhatLandsOnItOrMovesIt) {
  TwoPieces t;
  t.pairs.clear();
  VertexContact c;
  c.vertex = t.mesh.vertexCount() - 1;  // of piece 1
  c.normal = {0, 1, 0};
  c.approach = 0.1f;  // a vertex that came in slower than gravity in a step
  t.contacts.push_back(c);
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{0, 0}));
  t.contacts[0].approach = 2.0f;  // landing
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{0, 1}));
  t.contacts[0].approach = 0.0f;  // touching since the step before, but the piece still spins
  for (uint32_t v = 0; v < t.mesh.vertexCount(); ++v)
    if (t.piece[v] == 1) t.velocity[v] = cross(Vec3f{0, 0, 2}, t.mesh.pos[v] - Vec3f{1.5f, 0.5f, 0.5f});
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{0, 1}));
  for (Vec3f& v : t.velocity) v = {};
  t.moved = {1, 0};  // a moving collider pushes piece 0
  EXPECT_EQ(t.hit(), (std::vector<uint8_t>{1, 0}));
}

}  // namespace
}  // namespace csmfrac
