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

// Two tets sharing a face (volumes 1/6 and 1/3), node tags deliberately
// sparse and out of order, plus surface elements and sections to be skipped.
constexpr const char* kMsh22 =
    "$MeshFormat\n"
    "2.2 0 8\n"
    "$EndMeshFormat\n"
    "$PhysicalNames\n"
    "1\n"
    "3 1 \"solid\"\n"
    "$EndPhysicalNames\n"
    "$Nodes\n"
    "5\n"
    "40 0 0 1\n"
    "10 0 0 0\n"
    "20 1 0 0\n"
    "30 0 1 0\n"
    "99 1 1 1\n"
    "$EndNodes\n"
    "$Elements\n"
    "4\n"
    "1 15 2 0 10 10\n"
    "2 2 2 0 1 10 20 30\n"
    "3 4 2 1 1 10 20 30 40\n"
    "4 4 3 1 1 7 20 30 40 99\n"
    "$EndElements\n";

TEST(GmshReader, Reads22WithSparseTagsSkippingOtherElementsAndSections) {
  const auto dir = freshTempDir("gmsh22");
  const std::string path = writeFile(dir, "two.msh", kMsh22);
  const RawTetMesh raw = readGmsh(path);
  ASSERT_EQ(raw.points.size(), 5u);
  ASSERT_EQ(raw.tets.size(), 2u);
  // Tags map to indices in file order: 40->0, 10->1, 20->2, 30->3, 99->4.
  EXPECT_EQ(raw.tets[0], (Tet{1, 2, 3, 0}));
  EXPECT_EQ(raw.tets[1], (Tet{2, 3, 0, 4}));
  EXPECT_EQ(raw.points[4], (Vec3d{1, 1, 1}));
  EXPECT_EQ(raw.tetLine, (std::vector<std::size_t>{20, 21}));
  EXPECT_EQ(raw.source, path);
  expectConsistentMesh(buildTetMesh(raw, 4.0), 4.0, 0.5);
}

TEST(GmshReader, AcceptsWindowsLineEndings) {
  std::string crlf;
  for (const char* c = kMsh22; *c; ++c) {
    if (*c == '\n') crlf += '\r';
    crlf += *c;
  }
  const auto dir = freshTempDir("gmsh_crlf");
  const RawTetMesh raw = readGmsh(writeFile(dir, "two.msh", crlf));
  EXPECT_EQ(raw.points.size(), 5u);
  EXPECT_EQ(raw.tets.size(), 2u);
  EXPECT_EQ(raw.tetLine, (std::vector<std::size_t>{20, 21}));
}

TEST(GmshReader, Reads41WithEntitiesAndBlocks) {
  const auto dir = freshTempDir("gmsh41");
  const std::string path = writeFile(dir, "two.msh",
                                     "$MeshFormat\n"
                                     "4.1 0 8\n"
                                     "$EndMeshFormat\n"
                                     "$Entities\n"
                                     "0 0 0 1\n"
                                     "1 0 0 0 1 1 1 0 0\n"
                                     "$EndEntities\n"
                                     "$Nodes\n"
                                     "2 5 10 99\n"
                                     "2 1 1 2\n"  // parametric surface block: x y z u v
                                     "10\n"
                                     "20\n"
                                     "0 0 0 0.0 0.0\n"
                                     "1 0 0 1.0 0.0\n"
                                     "3 1 0 3\n"
                                     "30\n"
                                     "40\n"
                                     "99\n"
                                     "0 1 0\n"
                                     "0 0 1\n"
                                     "1 1 1\n"
                                     "$EndNodes\n"
                                     "$Elements\n"
                                     "2 3 1 3\n"
                                     "2 1 2 1\n"
                                     "1 10 20 30\n"
                                     "3 1 4 2\n"
                                     "2 10 20 30 40\n"
                                     "3 20 30 40 99\n"
                                     "$EndElements\n");
  const RawTetMesh raw = readGmsh(path);
  ASSERT_EQ(raw.points.size(), 5u);
  ASSERT_EQ(raw.tets.size(), 2u);
  EXPECT_EQ(raw.tets[0], (Tet{0, 1, 2, 3}));
  EXPECT_EQ(raw.tets[1], (Tet{1, 2, 3, 4}));
  EXPECT_EQ(raw.points[1], (Vec3d{1, 0, 0}));
  EXPECT_EQ(raw.tetLine, (std::vector<std::size_t>{28, 29}));
  expectConsistentMesh(buildTetMesh(raw, 0.5), 0.5, 0.5);
}

TEST(GmshReader, KeepsCornersOfTenNodeTets) {
  const auto dir = freshTempDir("gmsh_tet10");
  const std::string path = writeFile(dir, "t10.msh",
                                     "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
                                     "$Nodes\n10\n"
                                     "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
                                     "5 0.5 0 0\n6 0.5 0.5 0\n7 0 0.5 0\n8 0 0 0.5\n9 0 0.5 0.5\n10 0.5 0 0.5\n"
                                     "$EndNodes\n"
                                     "$Elements\n1\n1 11 0 1 2 3 4 5 6 7 8 9 10\n$EndElements\n");
  const RawTetMesh raw = readGmsh(path);
  ASSERT_EQ(raw.tets.size(), 1u);
  EXPECT_EQ(raw.tets[0], (Tet{0, 1, 2, 3}));
  EXPECT_EQ(raw.points.size(), 10u);  // edge nodes stay as (unused) points
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 1.0, &report);
  EXPECT_EQ(report.unusedVertices, 6u);
  expectConsistentMesh(mesh, 1.0, 1.0 / 6.0);
}

std::string mshError(const std::string& name, const std::string& text, ErrorKind* kind = nullptr) {
  const auto dir = freshTempDir("gmsh_" + name);
  const std::string path = writeFile(dir, "m.msh", text);
  return errorMessage([&] { buildTetMesh(readGmsh(path)); }, kind);
}
std::string mshPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("csmfrac_test_gmsh_" + name) / "m.msh").string();
}

const std::string kHead = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const std::string kNodes = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";

TEST(GmshReader, BinaryFileIsRejectedWithAHint) {
  std::string binary = "$MeshFormat\n4.1 1 8\n";
  binary += std::string("\x01\x00\x00\x00", 4);
  binary += "\n$EndMeshFormat\n";
  EXPECT_THAT(mshError("binary", binary),
              AllOf(HasSubstr(mshPath("binary") + ":2: "), HasSubstr("binary .msh is not supported, save as ASCII")));
}

TEST(GmshReader, MissingFileIsAnIoError) {
  const auto dir = freshTempDir("gmsh_missing");
  ErrorKind kind{};
  const std::string path = (dir / "absent.msh").string();
  EXPECT_THAT(errorMessage([&] { readGmsh(path); }, &kind), AllOf(HasSubstr(path + ": "), HasSubstr("cannot open file")));
  EXPECT_EQ(kind, ErrorKind::Io);
}

TEST(GmshReader, WrongDimension) {
  // Planar nodes (tag x y) are not a 3D mesh.
  EXPECT_THAT(mshError("dimension", kHead + "$Nodes\n2\n1 0 0\n2 1 0\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("dimension") + ":6: "),
                    HasSubstr("node line has 3 values, expected 4 (tag x y z)")));
}

TEST(GmshReader, EmptyFile) {
  EXPECT_THAT(mshError("empty", ""), AllOf(HasSubstr(mshPath("empty") + ":1: "), HasSubstr("empty file")));
}

TEST(GmshReader, TruncatedNodeList) {
  EXPECT_THAT(mshError("truncated", kHead + "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("truncated") + ":9: "),
                    HasSubstr("truncated section: expected 4 nodes, found 3")));
  EXPECT_THAT(mshError("cut", kHead + "$Nodes\n4\n1 0 0 0\n2 1 0 0\n"),
              AllOf(HasSubstr(mshPath("cut") + ":7: "), HasSubstr("truncated section: expected 4 nodes, found 2")));
}

TEST(GmshReader, BadCountsInHeader) {
  // One more node than declared: the section must end where the count says.
  EXPECT_THAT(mshError("count", kHead + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("count") + ":9: "), HasSubstr("expected $EndNodes, found '4'")));
  EXPECT_THAT(mshError("blocks",
                       "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                       "$Nodes\n1 5 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("blocks") + ":14: "),
                    HasSubstr("node blocks hold 4 nodes, the header declares 5")));
  EXPECT_THAT(mshError("tet_line", kHead + kNodes + "$Elements\n1\n1 4 0 1 2 3\n$EndElements\n"),
              AllOf(HasSubstr(mshPath("tet_line") + ":13: "), HasSubstr("tetrahedron line has 6 values, expected 7")));
}

TEST(GmshReader, UnknownNodeTagIsOutOfRange) {
  EXPECT_THAT(mshError("tag", kHead + kNodes + "$Elements\n1\n1 4 0 1 2 3 5\n$EndElements\n"),
              AllOf(HasSubstr(mshPath("tag") + ":13: "), HasSubstr("node tag 5 out of range (not in $Nodes)")));
  EXPECT_THAT(mshError("dup_tag", kHead + "$Nodes\n2\n1 0 0 0\n1 1 0 0\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("dup_tag") + ":7: "), HasSubstr("duplicate node tag 1")));
}

TEST(GmshReader, NonFiniteCoordinate) {
  EXPECT_THAT(mshError("nan", kHead + "$Nodes\n2\n1 0 0 0\n2 NaN 0 0\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("nan") + ":7: "), HasSubstr("non-finite x coordinate 'NaN'")));
  EXPECT_THAT(mshError("inf", kHead + "$Nodes\n1\n1 0 inf 0\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("inf") + ":6: "), HasSubstr("non-finite y coordinate 'inf'")));
}

TEST(GmshReader, MalformedAndUnsupportedInput) {
  EXPECT_THAT(mshError("version", "$MeshFormat\n4.0 0 8\n$EndMeshFormat\n"),
              AllOf(HasSubstr(mshPath("version") + ":2: "),
                    HasSubstr("unsupported Gmsh format version 4.0 (supported: 2.2 and 4.1)")));
  EXPECT_THAT(mshError("number", kHead + "$Nodes\n1\n1 0 0 0,5\n$EndNodes\n"),
              AllOf(HasSubstr(mshPath("number") + ":6: "), HasSubstr("malformed number '0,5' for z coordinate")));
  EXPECT_THAT(mshError("no_format", kNodes),
              AllOf(HasSubstr(mshPath("no_format") + ":1: "), HasSubstr("$Nodes before $MeshFormat")));
  EXPECT_THAT(mshError("unterminated", kHead + "$PhysicalNames\n1\n3 1 \"a\"\n"),
              AllOf(HasSubstr(mshPath("unterminated") + ":6: "),
                    HasSubstr("unterminated section $PhysicalNames, expected $EndPhysicalNames")));
  EXPECT_THAT(mshError("garbage", std::string("\x7f" "ELF\x02\x01\x01\x00\x00", 9)),
              AllOf(HasSubstr(mshPath("garbage") + ":1: "), HasSubstr("binary data in a text file")));
  ErrorKind kind{};
  EXPECT_THAT(mshError("no_tets", kHead + kNodes + "$Elements\n1\n1 2 0 1 2 3\n$EndElements\n", &kind),
              AllOf(HasSubstr(mshPath("no_tets") + ": "), HasSubstr("no tetrahedra (element type 4 or 11)")));
  EXPECT_EQ(kind, ErrorKind::Mesh);
}

TEST(GmshReader, DuplicatedAndDegenerateTetsNameTheirLine) {
  EXPECT_THAT(mshError("duplicate", kHead + kNodes + "$Elements\n2\n1 4 0 1 2 3 4\n2 4 0 4 3 2 1\n$EndElements\n"),
              AllOf(HasSubstr(mshPath("duplicate") + ":14: tet 1 "), HasSubstr("duplicate")));
  EXPECT_THAT(mshError("degenerate", kHead + "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 2 2 0\n$EndNodes\n" +
                                         "$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n"),
              AllOf(HasSubstr(mshPath("degenerate") + ":13: tet 0 "), HasSubstr("degenerate")));
}

}  // namespace
}  // namespace csmfrac
