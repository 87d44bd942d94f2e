// The stable piece ids in a run's files: the OBJ objects, the GLB nodes, the
// VTU cell data and summary.json name the same pieces at every frame of
// cube_pull; each frame's GLB passes the validator and reads back with the
// OBJ's triangles and bounds per piece; and summary.json's piece records
// hold what the world says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "csmfrac/export.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "glb_test_support.hpp"
#include "io/tinygltf.hpp"
#include "io_test_support.hpp"
#include "test_scenes.hpp"

namespace csmfrac {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string frameName(const char* stem, int frame, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%05d.%s", stem, frame, ext);
  return name;
}

// The K of every "o piece_K" line.
std::set<uint32_t> objPieceIds(const std::string& text) {
  std::set<uint32_t> ids;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("o piece_", 0) == 0) ids.insert(uint32_t(std::stoul(line.substr(8))));
  return ids;
}

// Per piece id: triangles, and the bounds of the vertices they use.
struct PieceShape {
  std::size_t triangles = 0;
  Vec3d lo{1e30, 1e30, 1e30}, hi{-1e30, -1e30, -1e30};
  void grow(const Vec3d& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
};

std::map<uint32_t, PieceShape> objShapes(const std::string& path) {
  const SurfaceFrame frame = readSurfaceFrame(path);
  std::map<uint32_t, PieceShape> out;
  for (std::size_t i = 0; i < frame.surface.triangles.size(); ++i) {
    PieceShape& shape = out[frame.surface.piece[i]];
    ++shape.triangles;
    for (uint32_t v : frame.surface.triangles[i]) shape.grow(frame.positions[v].cast<double>());
  }
  return out;
}

std::map<uint32_t, PieceShape> glbShapes(const std::string& bytes) {
  tinygltf::Model model;
  test::loadGlb(bytes, model);
  std::map<uint32_t, PieceShape> out;
  for (const tinygltf::Node& node : model.nodes) {
    EXPECT_EQ(node.name.rfind("piece_", 0), 0u);
    PieceShape& shape = out[uint32_t(std::stoul(node.name.substr(6)))];
    for (const tinygltf::Primitive& p : model.meshes[std::size_t(node.mesh)].primitives) {
      shape.triangles += model.accessors[std::size_t(p.indices)].count / 3;
      const tinygltf::Accessor& a = model.accessors[std::size_t(p.attributes.at("POSITION"))];
      shape.grow({a.minValues[0], a.minValues[1], a.minValues[2]});
      shape.grow({a.maxValues[0], a.maxValues[1], a.maxValues[2]});
    }
  }
  return out;
}

// The values of the VTU's "piece" cell data (ASCII).
std::set<uint32_t> vtuPieceIds(const std::string& text) {
  const std::size_t at = text.find("Name=\"piece\"");
  const std::size_t begin = text.find('>', at) + 1, end = text.find("</DataArray>", begin);
  std::istringstream in(text.substr(begin, end - begin));
  std::set<uint32_t> ids;
  for (uint32_t id; in >> id;) ids.insert(id);
  return ids;
}

// The pieces summary.json's piece_history says frame F shows.
std::set<uint32_t> historyIdsAt(const nlohmann::json& history, int frame) {
  std::set<uint32_t> ids;
  for (const nlohmann::json& r : history)
    if (r["born_frame"].get<int>() <= frame && (r["broken_frame"].is_null() || r["broken_frame"].get<int>() > frame))
      ids.insert(r["id"].get<uint32_t>());
  return ids;
}

TEST(PieceOutput, CubePullNamesTheSamePiecesInEveryFileAtEveryFrame) {
  const std::filesystem::path dir = test::freshTempDir("piece_output");
  const Scene scene = loadScene(test::shippedScenePath("cube_pull"), {"output.rest_obj=false", "output.glb=true", "output.format=ascii"});
  RunOptions options;
  options.outDir = dir.string();
  const RunSummary summary = runScene(scene, options);
  const nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
  const nlohmann::json& history = s["piece_history"];
  ASSERT_EQ(history.size(), 5u);  // one piece, broken twice in two
  EXPECT_TRUE(history[0]["parent"].is_null());
  EXPECT_EQ(history[0]["born_frame"], 0);
  for (const nlohmann::json& e : s["events"]) {
    if (e["new_pieces"].empty()) continue;
    for (const nlohmann::json& child : e["new_pieces"]) {
      EXPECT_EQ(history[child.get<std::size_t>()]["parent"], e["piece"]);
      EXPECT_EQ(history[child.get<std::size_t>()]["born_frame"], e["frame"]);
    }
    EXPECT_EQ(history[e["piece"].get<std::size_t>()]["broken_frame"], e["frame"]);
  }
  int changes = 0;
  std::set<uint32_t> previous;
  for (int frame = 1; frame <= scene.frames; ++frame) {
    const std::set<uint32_t> expected = historyIdsAt(history, frame);
    ASSERT_EQ(objPieceIds(slurp(dir / "frames" / frameName("surface", frame, "obj"))), expected) << "frame " << frame;
    ASSERT_EQ(vtuPieceIds(slurp(dir / "frames" / frameName("tets", frame, "vtu"))), expected) << "frame " << frame;
    const std::string glb = slurp(dir / "frames" / frameName("surface", frame, "glb"));
    ASSERT_EQ(glbProblem(glb), "") << "frame " << frame;
    const std::map<uint32_t, PieceShape> fromObj = objShapes((dir / "frames" / frameName("surface", frame, "obj")).string());
    const std::map<uint32_t, PieceShape> fromGlb = glbShapes(glb);
    ASSERT_EQ(fromGlb.size(), expected.size()) << "frame " << frame;
    for (const auto& [id, shape] : fromObj) {
      ASSERT_TRUE(fromGlb.count(id)) << "frame " << frame << " piece " << id;
      const PieceShape& g = fromGlb.at(id);
      EXPECT_EQ(g.triangles, shape.triangles) << "frame " << frame << " piece " << id;
      // The OBJ prints 7 significant digits of each float.
      EXPECT_LT(norm(g.lo - shape.lo) + norm(g.hi - shape.hi), 1e-5) << "frame " << frame << " piece " << id;
    }
    changes += expected != previous;
    previous = expected;
  }
  EXPECT_EQ(changes, 3);  // {0}, then the first break's two, then the second's
  // The end: final_pieces are the last frame's, with the world's figures.
  std::set<uint32_t> finalIds;
  double volume = 0.0;
  for (const nlohmann::json& p : s["final_pieces"]) {
    finalIds.insert(p["id"].get<uint32_t>());
    volume += p["rest_volume"].get<double>();
    EXPECT_GT(p["mass"].get<double>(), 0.0);
    EXPECT_EQ(p["center_of_mass"].size(), 3u);
  }
  EXPECT_EQ(finalIds, previous);
  EXPECT_NEAR(volume, summary.restVolumeFinal, 1e-9 * summary.restVolumeFinal);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace csmfrac
