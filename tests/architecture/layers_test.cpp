// The layers of docs/architecture.md, checked on the sources:
//   core <- mesh <- sim, fracture <- world <- io <- render <- apps
//                   sim <- gpu <- world
// A folder of src/ may include only its own headers and those of the
// layers below it; the public headers (include/csmfrac) belong to the
// layer that implements them. So sim never sees fracture or world, the
// fracture kernels see only the mesh and core, and nothing below world
// sees io or render.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// Layer of every src/ folder, and what each may include.
const std::map<std::string, std::set<std::string>> kAllowed = {
    {"core", {"core"}},
    {"mesh", {"core", "mesh"}},
    {"sim", {"core", "mesh", "sim"}},
    {"fracture", {"core", "mesh", "fracture"}},
    // The GPU backend runs the sim layer's sweeps; the world picks it.
    {"gpu", {"core", "mesh", "sim", "gpu"}},
    {"world", {"core", "mesh", "sim", "fracture", "gpu", "world"}},
    // Above world, only its public face: io and render never see the
    // simulation's or the fracture kernels' internals.
    {"io", {"core", "mesh", "world", "io"}},
    // render writes its PNGs with io's atomic file writer (csmfrac/export.hpp).
    {"render", {"core", "mesh", "world", "io", "render"}},
};

// The layer each public header belongs to.
const std::map<std::string, std::string> kPublicLayer = {
    {"csmfrac/vec3.hpp", "core"},     {"csmfrac/error.hpp", "core"},   {"csmfrac/index.hpp", "core"},
    {"csmfrac/settings.hpp", "core"}, {"csmfrac/tet_mesh.hpp", "mesh"}, {"csmfrac/generators.hpp", "mesh"},
    {"csmfrac/mesh_io.hpp", "io"},
    {"csmfrac/world.hpp", "world"},   {"csmfrac/scene.hpp", "io"},      {"csmfrac/run.hpp", "io"},
    {"csmfrac/export.hpp", "io"},     {"csmfrac/csmfrac.hpp", "io"},    {"csmfrac/gpu.hpp", "gpu"},
};

// The layer of an included path, or "" when it is not one of ours.
std::string layerOf(const std::string& include) {
  if (auto it = kPublicLayer.find(include); it != kPublicLayer.end()) return it->second;
  const std::size_t slash = include.find('/');
  if (slash == std::string::npos) return "";
  const std::string folder = include.substr(0, slash);
  return kAllowed.count(folder) ? folder : "";
}

// Every include, quoted or angled, as a path from src/ or include/: a
// relative one ("../world/x.hpp", "x.hpp") is resolved against the file's
// folder, so it cannot slip past as a path of no layer.
std::vector<std::string> includesOf(const fs::path& file, const fs::path& base) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*["<]([^">]+)[">])");
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!std::regex_search(line, m, kInclude)) continue;
    std::string inc = m[1];
    const fs::path beside = (file.parent_path() / inc).lexically_normal();
    if (fs::exists(beside)) inc = fs::relative(beside, base).generic_string();
    out.push_back(inc);
  }
  return out;
}

TEST(Architecture, SourceFoldersIncludeOnlyLowerLayers) {
  const fs::path root = fs::path(CSMFRAC_SOURCE_DIR);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root / "src")) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), root / "src");
    const std::string folder = rel.begin()->string();
    ASSERT_TRUE(kAllowed.count(folder)) << "src/" << folder << " has no layer: add it to this test and to docs/architecture.md";
    ++files;
    for (const std::string& inc : includesOf(entry.path(), root / "src")) {
      const std::string layer = layerOf(inc);
      if (layer.empty()) continue;  // a header next to the file, or a library's
      EXPECT_TRUE(kAllowed.at(folder).count(layer))
          << "src/" << rel.string() << " (layer " << folder << ") includes \"" << inc << "\" (layer " << layer << ")";
    }
  }
  EXPECT_GT(files, 50);  // the walk found the sources
}

TEST(Architecture, PublicHeadersIncludeOnlyTheirLayerAndBelow) {
  const fs::path root = fs::path(CSMFRAC_SOURCE_DIR);
  for (const auto& [header, layer] : kPublicLayer) {
    const fs::path file = root / "include" / header;
    ASSERT_TRUE(fs::exists(file)) << header;
    for (const std::string& inc : includesOf(file, root / "include")) {
      if (inc.find('/') == std::string::npos || inc.rfind("csmfrac/", 0) != 0) {
        // A library's header (<vector>, <nlohmann/json.hpp>) is fine; one of ours is not.
        EXPECT_TRUE(layerOf(inc).empty()) << header << " includes the internal \"" << inc << "\"";
        continue;
      }
      const std::string incLayer = layerOf(inc);
      ASSERT_FALSE(incLayer.empty()) << header << " includes \"" << inc << "\", which is not a public header";
      EXPECT_TRUE(inc.rfind("csmfrac/", 0) == 0) << header << " includes the internal \"" << inc << "\"";
      EXPECT_TRUE(kAllowed.at(layer).count(incLayer)) << header << " includes \"" << inc << "\" (layer " << incLayer << ")";
    }
  }
  // Every public header has a layer.
  for (const auto& entry : fs::directory_iterator(root / "include" / "csmfrac"))
    EXPECT_TRUE(kPublicLayer.count("csmfrac/" + entry.path().filename().string())) << entry.path();
}

}  // namespace
