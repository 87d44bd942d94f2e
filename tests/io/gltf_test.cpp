// Binary glTF output (surfaceGlb) and the validator written from the spec
// (glbProblem): what is written passes it and reads back in TinyGLTF with
// the pieces, triangles and bounds it was given, and each kind of damage
// the validator is there for is named.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "glb_test_support.hpp"
#include "io/tinygltf.hpp"
#include "mesh/surface_normals.hpp"
#include "io_test_support.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

// Two boxes side by side, as pieces 4 and 9, the second with its x = 3
// side's faces tagged as crack.
struct TwoBoxes {
  std::vector<Vec3f> pos;
  BoundarySurface surface;
};

TwoBoxes twoBoxes() {
  TwoBoxes b;
  const TetMesh first = test::gridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  const TetMesh second = test::gridBox({3, 0, 0}, {1, 2, 1}, 1, 2, 1);
  for (const TetMesh* mesh : {&first, &second}) {
    const uint32_t offset = uint32_t(b.pos.size());
    const BoundarySurface s = extractBoundary(*mesh);
    for (std::size_t i = 0; i < s.triangles.size(); ++i) {
      Tri t = s.triangles[i];
      for (uint32_t& v : t) v += offset;
      b.surface.triangles.push_back(t);
      bool crack = false;
      if (mesh == &second) crack = mesh->restPos[s.triangles[i][0]].x == 3.0f && mesh->restPos[s.triangles[i][1]].x == 3.0f &&
                                   mesh->restPos[s.triangles[i][2]].x == 3.0f;
      b.surface.tags.push_back(crack ? FaceTag::Crack : FaceTag::Surface);
      b.surface.piece.push_back(mesh == &first ? 4u : 9u);
      b.surface.ownerTet.push_back(0);
    }
    b.pos.insert(b.pos.end(), mesh->restPos.begin(), mesh->restPos.end());
  }
  return b;
}

struct Glb {
  nlohmann::json json;
  std::string bin;
};

Glb split(const std::string& bytes) {
  uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, bytes.data() + 12, 4);
  Glb g;
  g.json = nlohmann::json::parse(bytes.substr(20, jsonLength));
  if (bytes.size() > 28 + jsonLength) g.bin = bytes.substr(28 + jsonLength);
  return g;
}

std::string word(uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

std::string join(const Glb& g) {
  std::string json = g.json.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string out = "glTF" + word(2) + word(0) + word(uint32_t(json.size())) + word(0x4E4F534A) + json;
  if (!g.bin.empty()) out += word(uint32_t(g.bin.size())) + word(0x004E4942) + g.bin;
  const std::string length = word(uint32_t(out.size()));
  out.replace(8, 4, length);
  return out;
}

TEST(Gltf, WhatIsWrittenPassesTheValidatorAndReadsBackInTinyGltf) {
  const TwoBoxes b = twoBoxes();
  const std::string glb = surfaceGlb(b.surface, b.pos, "test");
  EXPECT_EQ(glbProblem(glb), "");
  tinygltf::Model model;
  ASSERT_TRUE(test::loadGlb(glb, model));
  ASSERT_EQ(model.nodes.size(), 2u);
  EXPECT_EQ(model.nodes[0].name, "piece_4");
  EXPECT_EQ(model.nodes[1].name, "piece_9");
  EXPECT_EQ(model.nodes[1].extras.Get("piece_id").GetNumberAsInt(), 9);
  ASSERT_EQ(model.materials.size(), 2u);
  EXPECT_EQ(model.materials[0].name, "surface");
  EXPECT_EQ(model.materials[1].name, "fracture");
  // Piece 4 has no crack: one primitive. Piece 9: its outer and crack faces.
  ASSERT_EQ(model.meshes[0].primitives.size(), 1u);
  ASSERT_EQ(model.meshes[1].primitives.size(), 2u);
  std::size_t triangles = 0;
  for (const tinygltf::Mesh& m : model.meshes)
    for (const tinygltf::Primitive& p : m.primitives) triangles += model.accessors[std::size_t(p.indices)].count / 3;
  EXPECT_EQ(triangles, b.surface.triangles.size());
  EXPECT_EQ(model.accessors[std::size_t(model.meshes[1].primitives[1].indices)].count / 3, 4u);  // 1 x 2 cells, 2 each
  const tinygltf::Accessor& box2 = model.accessors[std::size_t(model.meshes[1].primitives[0].attributes.at("POSITION"))];
  EXPECT_EQ(box2.minValues, (std::vector<double>{3, 0, 0}));
  EXPECT_EQ(box2.maxValues, (std::vector<double>{4, 2, 1}));
  // A box's corners get one normal per face they touch (90 degrees is past
  // the crease): 8 corners x 3 + 12 edge vertices x 2 + 6 face centres.
  const tinygltf::Accessor& box1 = model.accessors[std::size_t(model.meshes[0].primitives[0].attributes.at("POSITION"))];
  EXPECT_EQ(box1.count, 8u * 3u + 12u * 2u + 6u);
}

TEST(Gltf, TheValidatorNamesEachKindOfDamage) {
  const TwoBoxes b = twoBoxes();
  const std::string good = surfaceGlb(b.surface, b.pos, "");
  auto damaged = [&](const std::function<void(Glb&)>& change) {
    Glb g = split(good);
    change(g);
    return glbProblem(join(g));
  };
  EXPECT_EQ(damaged([](Glb&) {}), "");  // the test's own reassembly is sound

  std::string bytes = good;
  bytes[0] = 'X';
  EXPECT_EQ(glbProblem(bytes), "the magic is not \"glTF\"");
  EXPECT_EQ(glbProblem(good.substr(0, good.size() - 4)),
            "the header says " + std::to_string(good.size()) + " bytes, the file has " + std::to_string(good.size() - 4));
  EXPECT_EQ(glbProblem("glTF"), "only 4 bytes, less than a header and a chunk header");
  bytes = good;
  bytes[16] = 'x';
  EXPECT_EQ(glbProblem(bytes), "the first chunk is not JSON");

  EXPECT_EQ(damaged([](Glb& g) { g.json["asset"]["version"] = "1.0"; }), "asset.version is not \"2.0\"");
  EXPECT_EQ(damaged([](Glb& g) { g.json["scenes"][0] = nullptr; }), "scenes[0] is not an object");
  // A count that would wrap size_t around when multiplied by the stride.
  EXPECT_EQ(damaged([](Glb& g) { g.json["accessors"][0]["count"] = uint64_t(0x1555555555555556ull); })
                .rfind("accessor 0 (1537228672809129302 elements", 0),
            0u);
  EXPECT_EQ(damaged([](Glb& g) { g.json["buffers"][0]["byteLength"] = 0; }), "buffer 0 has byteLength 0 (§5.10: at least 1)");
  EXPECT_EQ(damaged([](Glb& g) { g.json["bufferViews"][0]["byteStride"] = 4; }),
            "accessor 0 elements of 12 bytes overlap (byteStride 4)");
  // The node trees: one parent each, no cycle, and scene roots are roots.
  EXPECT_EQ(damaged([](Glb& g) { g.json["nodes"][0]["children"] = {1}; }),
            "scene 0 lists node 1, which is another node's child");
  EXPECT_EQ(damaged([](Glb& g) {
              g.json["nodes"][0]["children"] = {1};
              g.json["nodes"][1]["children"] = {0};
            }),
            "node 0 is its own ancestor");
  EXPECT_EQ(damaged([](Glb& g) { g.json["nodes"][0]["children"] = {0}; }), "node 0 is its own child");
  // An index accessor's view has no byteStride.
  EXPECT_NE(damaged([](Glb& g) {
              const std::size_t ia = g.json["meshes"][0]["primitives"][0]["indices"].get<std::size_t>();
              g.json["bufferViews"][g.json["accessors"][ia]["bufferView"].get<std::size_t>()]["byteStride"] = 4;
            }).find("are in a bufferView with a byteStride"),
            std::string::npos);
  // A chunk of an unknown type after BIN is allowed (§4.4.3.1), if it fits.
  EXPECT_EQ(glbProblem([&] {
              std::string b = good + word(4) + word(0x12345678) + "abcd";
              b.replace(8, 4, word(uint32_t(b.size())));
              return b;
            }()),
            "");
  const std::size_t binSize = split(good).bin.size();
  EXPECT_EQ(damaged([](Glb& g) { g.json["buffers"][0]["byteLength"] = g.bin.size() + 100; }),
            "buffer 0 is " + std::to_string(binSize + 100) + " bytes, the BIN chunk " + std::to_string(binSize));
  EXPECT_EQ(damaged([](Glb& g) { g.json["bufferViews"][0]["byteOffset"] = g.bin.size(); }).rfind("bufferView 0 (bytes ", 0), 0u);
  EXPECT_EQ(damaged([](Glb& g) { g.json["accessors"][0]["count"] = 100000; }).rfind("accessor 0 (100000 elements", 0), 0u);
  EXPECT_EQ(damaged([](Glb& g) { g.json["accessors"][0]["min"][0] = -5.0; }),
            "mesh 0 primitive 0 POSITION (accessor 0) min/max are not its data's bounds");
  EXPECT_EQ(damaged([](Glb& g) { g.json["accessors"][0].erase("max"); }),
            "mesh 0 primitive 0 POSITION (accessor 0) has no min and max (§5.1.1: required for POSITION)");
  EXPECT_EQ(damaged([](Glb& g) { g.json["meshes"][0]["primitives"][0]["indices"] = 999; }),
            "mesh 0 primitive 0 indices refers to 999, which does not exist (" +
                std::to_string(split(good).json["accessors"].size()) + " there)");
  EXPECT_EQ(damaged([](Glb& g) { g.json["nodes"][1]["mesh"] = 7; }), "node 1 refers to 7, which does not exist (2 there)");
  EXPECT_EQ(damaged([](Glb& g) { g.json["scenes"][0]["nodes"][0] = 5; }),
            "scene 0 refers to 5, which does not exist (2 there)");
  // An index past the piece's vertices, written into the BIN chunk.
  EXPECT_EQ(damaged([](Glb& g) {
              const nlohmann::json& acc = g.json["accessors"][g.json["meshes"][0]["primitives"][0]["indices"].get<std::size_t>()];
              const std::size_t at = g.json["bufferViews"][acc["bufferView"].get<std::size_t>()].value("byteOffset", std::size_t(0));
              const uint32_t past = 100000;
              std::memcpy(g.bin.data() + at, &past, 4);
            }).rfind("mesh 0 primitive 0 index 0 is 100000, past its ", 0),
            0u);
  // A normal that is not of unit length.
  EXPECT_EQ(damaged([](Glb& g) {
              const nlohmann::json& acc = g.json["accessors"][g.json["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].get<std::size_t>()];
              const std::size_t at = g.json["bufferViews"][acc["bufferView"].get<std::size_t>()].value("byteOffset", std::size_t(0));
              const float two = 2.0f;
              std::memcpy(g.bin.data() + at, &two, 4);
            }).rfind("mesh 0 primitive 0 NORMAL normal 0 has length ", 0),
            0u);
}

// A face of no area (a flattened tet) has no direction: its corners get
// a unit normal all the same, so the file stays valid.
TEST(Gltf, AFaceOfNoAreaStillGetsUnitNormals) {
  BoundarySurface s;
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.tags = {FaceTag::Crack, FaceTag::Surface};
  s.piece = {0, 0};
  s.ownerTet = {0, 0};
  const std::vector<Vec3f> pos = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};  // triangle 0 is a line
  std::vector<Vec3f> normals;
  NormalScratch scratch;
  cornerNormals(pos, s, kDefaultCreaseDegrees, true, scratch, normals);
  ASSERT_EQ(normals.size(), 6u);
  EXPECT_EQ(normals[0], (Vec3f{0, 0, 0}));  // the line's corners: no normal
  EXPECT_NEAR(norm(normals[3] - Vec3f{0, 0, 1}), 0.0f, 1e-6f);
  const ShadedCorners corners = distinctCorners(s, normals);
  EXPECT_EQ(corners.vertex.size(), 6u);  // vertices 0 and 2 are in both faces, with different normals
  EXPECT_EQ(glbProblem(surfaceGlb(s, pos, "")), "");
}

// The OBJ's normals: a box's faces meet past the crease angle, so each face
// is flat and its corners share its one normal, written once: six in all.
TEST(ObjOutput, AFlatFacesCornersShareOneNormal) {
  const TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 2, 2, 2);
  const BoundarySurface surface = extractBoundary(mesh);
  const std::string obj = surfaceObjText(surface, mesh.restPos, "", "");
  std::size_t normals = 0;
  for (std::size_t at = obj.find("\nvn "); at != std::string::npos; at = obj.find("\nvn ", at + 1)) ++normals;
  EXPECT_EQ(normals, 6u);
  EXPECT_NE(obj.find("\nvn 0.000 0.000 1.000\n"), std::string::npos);
  EXPECT_NE(obj.find("\nvn -1.000 0.000 0.000\n"), std::string::npos);
  EXPECT_EQ(obj.find("-0.000"), std::string::npos);  // -0 is written as 0, so equal directions print alike
  EXPECT_EQ(surfaceObjText(surface, mesh.restPos, "", "", false).find("vn "), std::string::npos);
}

TEST(Gltf, AnEmptySurfaceIsAValidFileWithNoNodes) {
  const std::string glb = surfaceGlb(BoundarySurface{}, {}, "");
  EXPECT_EQ(glbProblem(glb), "");
  EXPECT_EQ(split(glb).json["nodes"].size(), 0u);
}

TEST(Gltf, ReadingAFrameBackRefusesAnObjThatIsNotOurs) {
  const std::filesystem::path dir = test::freshTempDir("gltf_frame");
  const std::string notOurs = test::writeFile(dir, "a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\no cube\nf 1 2 3\n");
  EXPECT_THAT([&] { readSurfaceFrame(notOurs); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("a.obj:4: object \"cube\" is not named piece_K")));
  const std::string noObject = test::writeFile(dir, "b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_THAT([&] { readSurfaceFrame(noObject); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("b.obj:4: a face before any \"o piece_K\" line")));
  const std::string ours =
      test::writeFile(dir, "c.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\no piece_12\nusemtl surface\nf 1 3 2\nusemtl fracture\nf 1 2 4\n");
  const SurfaceFrame frame = readSurfaceFrame(ours);
  ASSERT_EQ(frame.surface.triangles.size(), 2u);
  EXPECT_EQ(frame.surface.piece, (std::vector<uint32_t>{12, 12}));
  EXPECT_EQ(frame.surface.tags[0], FaceTag::Surface);
  EXPECT_EQ(frame.surface.tags[1], FaceTag::Crack);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace csmfrac
