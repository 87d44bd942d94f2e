#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "csmfrac/mesh_io.hpp"
#include "io/io_test_support.hpp"

namespace csmfrac {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using test::errorMessage;
using test::expectConsistentMesh;
using test::freshTempDir;
using test::writeFile;

// Two tets sharing the face (1, 2, 3): the corner tet of the unit cube and
// the one beyond it towards (1, 1, 1). Volumes 1/6 and 1/3.
constexpr const char* kTwoTetNode =
    "# two tets\n"
    "5 3 1 1   # points, dimension, attributes, markers\n"
    "\n"
    "0  0 0 0  7.5 1\n"
    "1  1 0 0  7.5 1\n"
    "   # a comment line inside the list\n"
    "2  0 1 0  7.5 1\n"
    "3  0 0 1  7.5 0\n"
    "4  1 1 1  7.5 0 # trailing comment\n";
constexpr const char* kTwoTetEle =
    "2 4 1\n"
    "0  0 1 2 3  1.0\n"
    "\n"
    "1  1 2 3 4  2.0\n";

TEST(TetGenFiles, ReadsCommentsBlankLinesAttributesAndMarkers) {
  const auto dir = freshTempDir("tetgen_basic");
  writeFile(dir, "two.node", kTwoTetNode);
  const std::string ele = writeFile(dir, "two.ele", kTwoTetEle);
  const RawTetMesh raw = readTetGen((dir / "two").string());
  ASSERT_EQ(raw.points.size(), 5u);
  ASSERT_EQ(raw.tets.size(), 2u);
  EXPECT_EQ(raw.points[4], (Vec3d{1, 1, 1}));
  EXPECT_EQ(raw.tets[0], (Tet{0, 1, 2, 3}));
  EXPECT_EQ(raw.tets[1], (Tet{1, 2, 3, 4}));
  EXPECT_EQ(raw.tetLine, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(raw.source, ele);

  const TetMesh mesh = buildTetMesh(raw, 3.0);
  expectConsistentMesh(mesh, 3.0, 0.5);
}

TEST(TetGenFiles, AcceptsNodeEleOrBaseName) {
  const auto dir = freshTempDir("tetgen_names");
  const std::string node = writeFile(dir, "two.node", kTwoTetNode);
  const std::string ele = writeFile(dir, "two.ele", kTwoTetEle);
  for (const std::string& path : {node, ele, (dir / "two").string()}) {
    const RawTetMesh raw = readTetGen(path);
    EXPECT_EQ(raw.points.size(), 5u) << path;
    EXPECT_EQ(raw.tets.size(), 2u) << path;
  }
}

TEST(TetGenFiles, DetectsOneBasedIndicesAndKeepsTetCornersOfTenNodeTets) {
  const auto dir = freshTempDir("tetgen_one_based");
  writeFile(dir, "m.node",
            "4 3 0 0\n"
            "1 0 0 0\n2 2 0 0\n3 0 2 0\n4 0 0 2\n");
  // Edge nodes of a 10-node tet reuse existing points here; only corners count.
  writeFile(dir, "m.ele",
            "1 10 0\n"
            "1  1 2 3 4  1 2 3 4 1 2\n");
  const RawTetMesh raw = readTetGen((dir / "m.ele").string());
  ASSERT_EQ(raw.tets.size(), 1u);
  EXPECT_EQ(raw.tets[0], (Tet{0, 1, 2, 3}));
  EXPECT_EQ(raw.points[1], (Vec3d{2, 0, 0}));
  expectConsistentMesh(buildTetMesh(raw, 2.0), 2.0, 8.0 / 6.0);
}

TEST(TetGenFiles, RoundTripIsExact) {
  const auto dir = freshTempDir("tetgen_round_trip");
  // Irrational-looking coordinates exercise the %.9g float round trip.
  const TetMesh original = buildTetMesh(makeGridBox({0.1, -0.3, 1.0 / 3.0}, {1.7, 0.9, 2.3}, 2, 3, 4), 2.5);
  writeTetGen(original, (dir / "grid.node").string());
  const TetMesh reread = buildTetMesh(readTetGen((dir / "grid").string()), 2.5);
  ASSERT_EQ(reread.vertexCount(), 60u);
  ASSERT_EQ(reread.tetCount(), 144u);
  EXPECT_EQ(reread.restPos, original.restPos);
  EXPECT_EQ(reread.tets, original.tets);
  EXPECT_DOUBLE_EQ(totalRestVolume(reread), totalRestVolume(original));
  expectConsistentMesh(reread, 2.5, 1.7 * 0.9 * 2.3);
}

TEST(TetGenFiles, WritesOnlyTheValidPartWithRemappedIndices) {
  const auto dir = freshTempDir("tetgen_valid_part");
  RawTetMesh raw = makeGridBox({0, 0, 0}, {1, 1, 1}, 2, 1, 1);
  // An unused point in front shifts every index; buildTetMesh flags it invalid.
  raw.points.insert(raw.points.begin(), Vec3d{9, 9, 9});
  for (Tet& tet : raw.tets) {
    for (uint32_t& v : tet) ++v;
  }
  TetMesh mesh = buildTetMesh(raw);
  ASSERT_EQ(mesh.validVertexCount(), 12u);
  // Dropping the six tets of the second cell leaves its four far corners unused.
  for (std::size_t t = 6; t < 12; ++t) mesh.tetValid[t] = 0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (mesh.restPos[v].x > 0.75f) mesh.vertexValid[v] = 0;
  }
  writeTetGen(mesh, (dir / "part").string());
  const TetMesh part = buildTetMesh(readTetGen((dir / "part").string()));
  ASSERT_EQ(part.vertexCount(), 8u);
  ASSERT_EQ(part.tetCount(), 6u);
  for (const Vec3f& p : part.restPos) {
    EXPECT_LE(p.x, 0.5f);
    EXPECT_NE(p.x, 9.0f);
  }
  expectConsistentMesh(part, 1.0, 0.5);
}

TEST(TetGenFiles, WriteFailsOnUnwritablePath) {
  const TetMesh mesh = buildTetMesh(makeSingleTet());
  ErrorKind kind{};
  const std::string message = errorMessage([&] { writeTetGen(mesh, "/nonexistent_dir_csmfrac/x"); }, &kind);
  // Both targets are checked before either is written, .ele first.
  EXPECT_EQ(message, "/nonexistent_dir_csmfrac/x.ele: cannot write: its folder /nonexistent_dir_csmfrac does not exist");
  EXPECT_EQ(kind, ErrorKind::Io);
}

std::string fileText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The pair must never mismatch: .ele is replaced first, so when it cannot be
// written the old .node (and everything else) is left exactly as it was.
TEST(TetGenFiles, FailedWriteLeavesTheOldPairUntouched) {
  const auto dir = freshTempDir("tetgen_write_atomic");
  const std::string oldNode = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  const std::string node = writeFile(dir, "out.node", oldNode);
  std::filesystem::create_directory(dir / "out.ele");
  std::filesystem::create_directory(dir / "out.ele" / "keep");  // rename() cannot put a file over a directory
  const TetMesh mesh = buildTetMesh(makeGridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1));
  ErrorKind kind{};
  const std::string message = errorMessage([&] { writeTetGen(mesh, (dir / "out").string()); }, &kind);
  EXPECT_THAT(message, AllOf(HasSubstr((dir / "out.ele").string() + ": "), HasSubstr("cannot write: it exists and is not a regular file")));
  EXPECT_EQ(kind, ErrorKind::Io);
  EXPECT_EQ(fileText(node), oldNode);
  EXPECT_TRUE(std::filesystem::is_directory(dir / "out.ele" / "keep"));
  std::set<std::string> left;  // no temporary file stays behind
  for (const auto& entry : std::filesystem::directory_iterator(dir)) left.insert(entry.path().filename().string());
  EXPECT_EQ(left, (std::set<std::string>{"out.ele", "out.node"}));

  // Once the obstacle is gone the same call writes a matching pair.
  std::filesystem::remove_all(dir / "out.ele");
  writeTetGen(mesh, (dir / "out").string());
  const RawTetMesh back = readTetGen((dir / "out").string());
  EXPECT_EQ(back.points.size(), 8u);
  EXPECT_EQ(back.tets.size(), 6u);
}

// Writes `node` and `ele` and returns the message readTetGen + buildTetMesh throw.
std::string loadError(const std::string& name, const std::string& node, const std::string& ele,
                      ErrorKind* kind = nullptr) {
  const auto dir = freshTempDir("tetgen_" + name);
  writeFile(dir, "m.node", node);
  writeFile(dir, "m.ele", ele);
  return errorMessage([&] { buildTetMesh(readTetGen((dir / "m").string())); }, kind);
}
std::string nodePath(const std::string& name) { return (std::filesystem::temp_directory_path() / ("csmfrac_test_tetgen_" + name) / "m.node").string(); }
std::string elePath(const std::string& name) { return (std::filesystem::temp_directory_path() / ("csmfrac_test_tetgen_" + name) / "m.ele").string(); }

constexpr const char* kGoodNode = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
constexpr const char* kGoodEle = "1 4 0\n0 0 1 2 3\n";

TEST(TetGenFiles, MissingFileIsAnIoError) {
  const auto dir = freshTempDir("tetgen_missing");
  ErrorKind kind{};
  const std::string message = errorMessage([&] { readTetGen((dir / "absent").string()); }, &kind);
  EXPECT_EQ(kind, ErrorKind::Io);
  EXPECT_THAT(message, AllOf(HasSubstr((dir / "absent.node").string()), HasSubstr("cannot open file")));
}

TEST(TetGenFiles, EmptyFile) {
  EXPECT_THAT(loadError("empty", "", kGoodEle), AllOf(HasSubstr(nodePath("empty") + ":1: "), HasSubstr("empty file")));
  EXPECT_THAT(loadError("empty_ele", kGoodNode, "# only a comment\n\n"),
              AllOf(HasSubstr(elePath("empty_ele") + ":2: "), HasSubstr("empty file")));
}

TEST(TetGenFiles, TruncatedNodeList) {
  EXPECT_THAT(loadError("truncated", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n", kGoodEle),
              AllOf(HasSubstr(nodePath("truncated") + ":4: "),
                    HasSubstr("truncated file: header declares 4 points, found 3")));
  EXPECT_THAT(loadError("truncated_ele", kGoodNode, "2 4 0\n0 0 1 2 3\n"),
              AllOf(HasSubstr(elePath("truncated_ele") + ":2: "),
                    HasSubstr("truncated file: header declares 2 tetrahedra, found 1")));
}

TEST(TetGenFiles, BadCountsInHeader) {
  // The header promises an attribute column the lines do not have.
  EXPECT_THAT(loadError("bad_attributes", "4 3 1 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("bad_attributes") + ":2: "),
                    HasSubstr("point line has 4 values, expected 5")));
  EXPECT_THAT(loadError("bad_count", "-4 3 0 0\n", kGoodEle),
              AllOf(HasSubstr(nodePath("bad_count") + ":1: "), HasSubstr("bad point count -4 in header")));
  EXPECT_THAT(loadError("bad_markers", "4 3 0 2\n", kGoodEle),
              AllOf(HasSubstr(nodePath("bad_markers") + ":1: "), HasSubstr("bad boundary marker flag 2")));
  EXPECT_THAT(loadError("bad_corners", kGoodNode, "1 8 0\n0 0 1 2 3 0 1 2 3\n"),
              AllOf(HasSubstr(elePath("bad_corners") + ":1: "),
                    HasSubstr("unsupported 8 nodes per tetrahedron in header (must be 4 or 10)")));
  EXPECT_THAT(loadError("extra_points", std::string(kGoodNode) + "4 5 5 5\n", kGoodEle),
              AllOf(HasSubstr(nodePath("extra_points") + ":6: "),
                    HasSubstr("unexpected data after the 4 points declared in the header")));
  EXPECT_THAT(loadError("long_header", "4 3 0 0 0\n", kGoodEle),
              AllOf(HasSubstr(nodePath("long_header") + ":1: "), HasSubstr("bad .node header")));
}

// "4 + attributes + markers" used to overflow and report a line of
// 9223372036854775812 expected values; the header itself is now at fault.
TEST(TetGenFiles, HugeAttributeCountsAreRejectedAtTheHeader) {
  ErrorKind kind{};
  EXPECT_EQ(loadError("huge_node_attributes", "4 3 9223372036854775807 1\n0 0 0 0 1\n", kGoodEle, &kind),
            nodePath("huge_node_attributes") +
                ":1: bad attribute count 9223372036854775807 in header (must be 0 to 1000000)");
  EXPECT_EQ(kind, ErrorKind::Parse);
  EXPECT_EQ(loadError("many_node_attributes", "4 3 1000001 0\n", kGoodEle),
            nodePath("many_node_attributes") + ":1: bad attribute count 1000001 in header (must be 0 to 1000000)");
  EXPECT_EQ(loadError("huge_ele_attributes", kGoodNode, "1 4 9223372036854775807\n0 0 1 2 3\n"),
            elePath("huge_ele_attributes") +
                ":1: bad attribute count 9223372036854775807 in header (must be 0 to 1000000)");
  EXPECT_EQ(loadError("negative_ele_attributes", kGoodNode, "1 4 -9223372036854775807\n0 0 1 2 3\n"),
            elePath("negative_ele_attributes") +
                ":1: bad attribute count -9223372036854775807 in header (must be 0 to 1000000)");
  EXPECT_EQ(loadError("huge_markers", "4 3 0 9223372036854775807\n", kGoodEle),
            nodePath("huge_markers") +
                ":1: bad boundary marker flag 9223372036854775807 in header (must be 0 or 1)");
}

TEST(TetGenFiles, WrongDimension) {
  EXPECT_THAT(loadError("dimension", "4 2 0 0\n0 0 0\n1 1 0\n2 0 1\n3 1 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("dimension") + ":1: "),
                    HasSubstr("wrong dimension 2 in header, only 3 is supported")));
}

TEST(TetGenFiles, IndexOutOfRange) {
  EXPECT_THAT(loadError("range", kGoodNode, "1 4 0\n0 0 1 2 4\n"),
              AllOf(HasSubstr(elePath("range") + ":2: "), HasSubstr("vertex index 4 out of range 0..3")));
  // 1-based files make 0 the out-of-range index.
  EXPECT_THAT(loadError("range_one_based", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", "1 4 0\n1 0 1 2 3\n"),
              AllOf(HasSubstr(elePath("range_one_based") + ":2: "), HasSubstr("vertex index 0 out of range 1..4")));
  EXPECT_THAT(loadError("first_index", "4 3 0 0\n5 0 0 0\n6 1 0 0\n7 0 1 0\n8 0 0 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("first_index") + ":2: "), HasSubstr("first point index must be 0 or 1, found 5")));
  EXPECT_THAT(loadError("sequence", "4 3 0 0\n0 0 0 0\n1 1 0 0\n3 0 1 0\n2 0 0 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("sequence") + ":4: "), HasSubstr("point index 3 out of sequence, expected 2")));
}

TEST(TetGenFiles, NonFiniteCoordinate) {
  EXPECT_THAT(loadError("nan", "4 3 0 0\n0 0 0 0\n1 1 nan 0\n2 0 1 0\n3 0 0 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("nan") + ":3: "), HasSubstr("non-finite y coordinate 'nan'")));
  EXPECT_THAT(loadError("inf", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 -inf\n", kGoodEle),
              AllOf(HasSubstr(nodePath("inf") + ":5: "), HasSubstr("non-finite z coordinate '-inf'")));
}

TEST(TetGenFiles, MalformedNumber) {
  EXPECT_THAT(loadError("malformed", "4 3 0 0\n0 0 0 0\n1 1.0x 0 0\n2 0 1 0\n3 0 0 1\n", kGoodEle),
              AllOf(HasSubstr(nodePath("malformed") + ":3: "), HasSubstr("malformed number '1.0x' for x coordinate")));
  EXPECT_THAT(loadError("malformed_index", kGoodNode, "1 4 0\n0 0 1 2 3.5\n"),
              AllOf(HasSubstr(elePath("malformed_index") + ":2: "), HasSubstr("malformed integer '3.5' for vertex index")));
}

TEST(TetGenFiles, BinaryGarbage) {
  std::mt19937 random(7);
  std::string garbage(512, '\0');
  for (char& c : garbage) c = static_cast<char>(random() & 0xff);
  garbage[0] = '\x01';  // deterministic: the very first byte is a control byte
  EXPECT_THAT(loadError("garbage", garbage, kGoodEle),
              AllOf(HasSubstr(nodePath("garbage") + ":1: "), HasSubstr("binary data in a text file (byte 0x01)")));
}

TEST(TetGenFiles, DuplicatedTetIsRejectedWithItsLine) {
  ErrorKind kind{};
  EXPECT_THAT(loadError("duplicate", kGoodNode, "2 4 0\n0 0 1 2 3\n# same tet again, other order\n1 1 2 3 0\n", &kind),
              AllOf(HasSubstr(elePath("duplicate") + ":4: tet 1 "), HasSubstr("duplicate")));
  EXPECT_EQ(kind, ErrorKind::Mesh);
}

TEST(TetGenFiles, DegenerateTetIsRejectedWithItsLine) {
  ErrorKind kind{};
  EXPECT_THAT(loadError("degenerate", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 1 1 0\n", "1 4 0\n\n0 0 1 2 3\n", &kind),
              AllOf(HasSubstr(elePath("degenerate") + ":3: tet 0 "), HasSubstr("degenerate")));
  EXPECT_EQ(kind, ErrorKind::Mesh);
}

}  // namespace
}  // namespace csmfrac
