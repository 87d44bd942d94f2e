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

using test::cubeSurface;

TEST(IoTetrahedralize, UnitCubeIsFilledQuietlyAndPositively) {
  testing::internal::CaptureStdout();
  const RawTetMesh raw = tetrahedralize(cubeSurface(), "pq1.414a0.02");
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");  // "Q" was added
  EXPECT_EQ(raw.source, "test cube");
  EXPECT_GT(raw.tets.size(), 50u);
  BuildReport report;
  const TetMesh mesh = buildTetMesh(raw, 5.0, &report);
  EXPECT_EQ(report.reorientedTets, 0u);
  expectConsistentMesh(mesh, 5.0, 1.0, 1e-9);
}

TEST(IoTetrahedralize, SelfIntersectingSurfaceGivesANamedError) {
  TriangleSurface a = cubeSurface();
  const TriangleSurface b = cubeSurface({0.5, 0.5, 0.5});
  const auto shift = static_cast<uint32_t>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Tri t : b.triangles) a.triangles.push_back({t[0] + shift, t[1] + shift, t[2] + shift});
  ErrorKind kind{};
  EXPECT_THAT(errorMessage([&] { tetrahedralize(a, "pq"); }, &kind),
              AllOf(HasSubstr("test cube: TetGen failed with switches \"pqQ\": "), HasSubstr("intersects itself")));
  EXPECT_EQ(kind, ErrorKind::Mesh);
}

TEST(IoTetrahedralize, RejectsBadInputBeforeCallingTetGen) {
  TriangleSurface s = cubeSurface();
  s.triangles.push_back({0, 1, 8});
  EXPECT_THAT(errorMessage([&] { tetrahedralize(s, "pq"); }),
              HasSubstr("test cube: facet 12 uses point 8 out of range (8 points)"));
  TriangleSurface empty;
  empty.source = "nothing";
  EXPECT_THAT(errorMessage([&] { tetrahedralize(empty, "pq"); }), HasSubstr("nothing: nothing to tetrahedralize"));
}

// A square listed twice, once per side: closed, but with no volume inside.
// The two sides are split along different diagonals, so that every edge has
// two triangles (closed and manifold) and only the flatness is wrong.
// `lift` tilts it out of the z = 0 plane.
TriangleSurface flatSquare(double lift) {
  TriangleSurface s;
  s.points = {{0, 0, 0}, {1, 0, lift}, {1, 1, lift}, {0, 1, 0}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 0, 3}, {1, 3, 2}};
  s.source = "flat.obj";
  return s;
}

// Runs `f` and returns what reached the process's stdout and stderr (file
// descriptors 1 and 2, so a forked child's output is caught too).
template <typename F>
std::string printedBy(F&& f) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  f();
  const std::string out = testing::internal::GetCapturedStdout();
  return out + testing::internal::GetCapturedStderr();
}

// TetGen used to abort on these with its own "Assertion `maxz > 0' failed"
// on stderr before our message; they are now refused before TetGen runs.
TEST(IoTetrahedralize, FlatOrTooSmallSurfacesAreRejectedBeforeTetGen) {
  std::string message;
  ErrorKind kind{};
  EXPECT_EQ(printedBy([&] { message = errorMessage([] { tetrahedralize(flatSquare(0.0), "pq"); }, &kind); }), "");
  EXPECT_EQ(message, "flat.obj: surface is flat: its bounding box is 1 x 1 x 0 (no extent in z), so it encloses "
                     "no volume");
  EXPECT_EQ(kind, ErrorKind::Mesh);

  // Near-zero counts as zero: 1e-12 of a unit diagonal.
  TriangleSurface thin = flatSquare(0.0);
  thin.points[0].z = 1e-12;
  EXPECT_THAT(errorMessage([&] { tetrahedralize(thin, "pq"); }),
              HasSubstr("flat.obj: surface is flat: its bounding box is 1 x 1 x 1e-12 (no extent in z)"));

  TriangleSurface point = flatSquare(0.0);
  for (Vec3d& p : point.points) p = {2, 3, 4};
  EXPECT_EQ(errorMessage([&] { tetrahedralize(point, "pq"); }),
            "flat.obj: surface is flat: all 4 points are at the same place, so it encloses no volume");

  TriangleSurface three;
  three.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  three.triangles = {{0, 1, 2}, {0, 2, 1}};
  three.source = "tri.stl";
  EXPECT_EQ(errorMessage([&] { tetrahedralize(three, "pq"); }),
            "tri.stl: surface is flat: 3 points cannot enclose a volume (at least 4 needed)");

  // Through the file reader, as `csmfrac mesh tetrahedralize` calls it.
  const auto dir = freshTempDir("flat_obj");
  const std::string obj =
      writeFile(dir, "flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\nf 1 3 2\nf 1 4 3\n");
  EXPECT_EQ(printedBy([&] { message = errorMessage([&] { readMeshFile(obj); }); }), "");
  EXPECT_EQ(message, obj + ": surface is flat: its bounding box is 1 x 1 x 0 (no extent in z), so it encloses "
                           "no volume");
}

// A tilted flat square passes the bounding-box check, so TetGen itself
// refuses it, printing "All vertices are coplanar" on stdout; only our
// one-line error may reach the user.
TEST(IoTetrahedralize, TetGenPrintsNothingWhenItFails) {
  std::string message;
  EXPECT_EQ(printedBy([&] { message = errorMessage([] { tetrahedralize(flatSquare(1.0), "pq"); }); }), "");
  EXPECT_THAT(message, AllOf(HasSubstr("flat.obj: TetGen failed with switches \"pqQ\": "), HasSubstr("code 10")));
}

// TetGen used to get these and answer only "no tetrahedra produced"; they
// are now refused before it runs, naming the open edges and holes.
TEST(IoTetrahedralize, OpenOrNonManifoldSurfacesAreRefusedBeforeTetGen) {
  TriangleSurface open = cubeSurface({0, 0, 0}, "cube_open.obj");
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);  // the face x = 0
  std::string message;
  ErrorKind kind{};
  EXPECT_EQ(printedBy([&] { message = errorMessage([&] { tetrahedralize(open, "pq1.414"); }, &kind); }), "");
  EXPECT_EQ(message, "cube_open.obj: the surface is not closed: 4 open edges in 1 hole");
  EXPECT_EQ(kind, ErrorKind::Mesh);

  // Checked before the volume bound: an open surface has no volume to bound.
  EXPECT_EQ(errorMessage([&] { tetrahedralize(open, "pqa1e-12"); }),
            "cube_open.obj: the surface is not closed: 4 open edges in 1 hole");

  TriangleSurface doubled = cubeSurface({0, 0, 0}, "doubled.stl");
  doubled.triangles.push_back(doubled.triangles[0]);
  EXPECT_EQ(errorMessage([&] { tetrahedralize(doubled, "pq"); }),
            "doubled.stl: the surface is not manifold: 3 edges shared by more than two faces");

  // Through the file reader, as `csmfrac mesh tetrahedralize` and a
  // scene's mesh.file call it: the cube without its top face (z = 1).
  const auto dir = freshTempDir("open_obj");
  const std::string obj = writeFile(dir, "cube_open.obj",
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                    "f 1 4 3 2\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  EXPECT_EQ(errorMessage([&] { readMeshFile(obj); }), obj + ": the surface is not closed: 4 open edges in 1 hole");
}

TEST(IoReadMeshFile, DispatchesOnExtensionIgnoringCase) {
  const auto dir = freshTempDir("read_mesh_file");
  const std::string msh = writeFile(dir, "tet.MSH",
                                    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n"
                                    "1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                                    "$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n");
  EXPECT_EQ(readMeshFile(msh).tets.size(), 1u);

  writeTetGen(buildTetMesh(makeGridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1)), (dir / "box.1").string());
  EXPECT_EQ(readMeshFile((dir / "box.1.ele").string()).tets.size(), 6u);
  EXPECT_EQ(readMeshFile((dir / "box.1").string()).tets.size(), 6u);  // base name, as tetgen names output

  const std::string obj = writeFile(dir, "cube.Obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                                    "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n");
  const RawTetMesh fromObj = readMeshFile(obj, "pq1.2a0.01");
  EXPECT_EQ(fromObj.source, obj);
  expectConsistentMesh(buildTetMesh(fromObj, 1.0), 1.0, 1.0, 1e-9);
  // The switches reach TetGen: a tighter volume bound gives more tets.
  EXPECT_GT(fromObj.tets.size(), readMeshFile(obj, "pq1.414").tets.size());
}

TEST(IoReadMeshFile, UnknownExtensionListsSupportedOnes) {
  ErrorKind kind{};
  EXPECT_THAT(errorMessage([] { readMeshFile("/tmp/some/mesh.vtk"); }, &kind),
              AllOf(HasSubstr("/tmp/some/mesh.vtk: "),
                    HasSubstr("unsupported mesh file extension '.vtk' (supported: .node, .ele, .msh, .obj, .stl, .ply)")));
  EXPECT_EQ(kind, ErrorKind::Usage);
}

}  // namespace
}  // namespace csmfrac
