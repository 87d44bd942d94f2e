#include <array>
#include <bit>
#include <cstring>
#include <limits>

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

// Unit cube: corner c has x = bit 0, y = bit 1, z = bit 2; one outward quad per face.
constexpr std::array<std::array<uint32_t, 4>, 6> kCubeQuads = {{
    {0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}};
Vec3d cubeCorner(uint32_t c) { return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; }

std::array<std::array<uint32_t, 3>, 12> cubeTriangles() {
  std::array<std::array<uint32_t, 3>, 12> triangles{};
  for (std::size_t q = 0; q < 6; ++q) {
    const auto& quad = kCubeQuads[q];
    triangles[2 * q] = {quad[0], quad[1], quad[2]};
    triangles[2 * q + 1] = {quad[0], quad[2], quad[3]};
  }
  return triangles;
}

// Every cube file must give the 8 corners and 12 triangles, and TetGen must
// fill exactly the unit volume.
void expectUnitCube(const TriangleSurface& surface) {
  EXPECT_EQ(surface.points.size(), 8u);
  EXPECT_EQ(surface.triangles.size(), 12u);
  const RawTetMesh raw = tetrahedralize(surface, kDefaultTetGenSwitches);
  EXPECT_EQ(raw.source, surface.source);
  const TetMesh mesh = buildTetMesh(raw, 7.0);
  expectConsistentMesh(mesh, 7.0, 1.0, 1e-9);
}

// ------------------------------------------------------------------ OBJ

constexpr const char* kCubeObj =
    "# unit cube, one face per index form\n"
    "mtllib cube.mtl\n"
    "o cube\n"
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1 1.0\n"
    "vt 0 0\n"
    "vn 0 0 1\n"
    "g faces\nusemtl m\ns off\n"
    "f 1 5 7 3\n"
    "f 2/1 4/1 8/1 6/1\n"
    "f 1//1 2//1 6//1 5//1\n"
    "f 3/1/1 7/1/1 8/1/1 4/1/1\n"
    "f -8 -6 -5 -7  # negative: counted back from the last vertex\n"
    "f 5 6 8 7\n"
    "l 1 2\n";

TEST(SurfaceObj, ReadsEveryIndexFormAndFanTriangulates) {
  const auto dir = freshTempDir("obj_cube");
  const std::string path = writeFile(dir, "cube.obj", kCubeObj);
  const TriangleSurface surface = readSurface(path);
  EXPECT_EQ(surface.source, path);
  ASSERT_EQ(surface.triangles.size(), 12u);
  EXPECT_EQ(surface.triangles[0], (Tri{0, 4, 6}));
  EXPECT_EQ(surface.triangles[1], (Tri{0, 6, 2}));
  EXPECT_EQ(surface.triangles[8], (Tri{0, 2, 3}));  // from the negative indices
  EXPECT_EQ(surface.points[7], (Vec3d{1, 1, 1}));
  expectUnitCube(surface);
}

TEST(SurfaceObj, IgnoresAByteOrderMark) {
  const auto dir = freshTempDir("obj_bom");
  // The mark sits right before the first vertex, which must not be lost.
  const std::string obj = kCubeObj;
  const std::string text = "\xEF\xBB\xBF" + obj.substr(obj.find("v 0 0 0"));
  expectUnitCube(readSurface(writeFile(dir, "cube.obj", text)));
}

std::string surfaceError(const std::string& name, const std::string& file, const std::string& bytes,
                         ErrorKind* kind = nullptr) {
  const auto dir = freshTempDir("surface_" + name);
  const std::string path = writeFile(dir, file, bytes);
  return errorMessage([&] { readSurface(path); }, kind);
}
std::string surfacePath(const std::string& name, const std::string& file) {
  return (std::filesystem::temp_directory_path() / ("csmfrac_test_surface_" + name) / file).string();
}

TEST(SurfaceObj, MalformedFilesNameTheLine) {
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  EXPECT_THAT(surfaceError("obj_range", "m.obj", verts + "f 1 2 3\nf 1 2 9\n"),
              AllOf(HasSubstr(surfacePath("obj_range", "m.obj") + ":6: "),
                    HasSubstr("vertex index 9 out of range (the file has 4 vertices)")));
  EXPECT_THAT(surfaceError("obj_negative", "m.obj", verts + "f -1 -2 -5\n"),
              AllOf(HasSubstr(surfacePath("obj_negative", "m.obj") + ":5: "),
                    HasSubstr("vertex index -5 out of range (4 vertices so far)")));
  EXPECT_THAT(surfaceError("obj_zero", "m.obj", verts + "f 0 1 2\n"),
              AllOf(HasSubstr(surfacePath("obj_zero", "m.obj") + ":5: "), HasSubstr("vertex index 0 out of range")));
  EXPECT_THAT(surfaceError("obj_nan", "m.obj", "v 0 0 0\nv 1 nan 0\n"),
              AllOf(HasSubstr(surfacePath("obj_nan", "m.obj") + ":2: "), HasSubstr("non-finite y coordinate 'nan'")));
  EXPECT_THAT(surfaceError("obj_inf", "m.obj", "v inf 0 0\n"),
              AllOf(HasSubstr(surfacePath("obj_inf", "m.obj") + ":1: "), HasSubstr("non-finite x coordinate 'inf'")));
  EXPECT_THAT(surfaceError("obj_empty", "m.obj", "# nothing\n"),
              AllOf(HasSubstr(surfacePath("obj_empty", "m.obj") + ":1: "), HasSubstr("empty file")));
  EXPECT_THAT(surfaceError("obj_short", "m.obj", verts + "f 1 2\n"),
              AllOf(HasSubstr(surfacePath("obj_short", "m.obj") + ":5: "),
                    HasSubstr("face with 2 vertices, at least 3 needed")));
  EXPECT_THAT(surfaceError("obj_bad", "m.obj", verts + "f 1 2 x/1\n"),
              AllOf(HasSubstr(surfacePath("obj_bad", "m.obj") + ":5: "), HasSubstr("malformed face vertex 'x/1'")));
  EXPECT_THAT(surfaceError("obj_dim", "m.obj", "v 1 2\n"),
              AllOf(HasSubstr(surfacePath("obj_dim", "m.obj") + ":1: "),
                    HasSubstr("vertex line has 2 values, expected \"v x y z [w]\"")));
  EXPECT_THAT(surfaceError("obj_garbage", "m.obj", std::string("v 0 0 0\n\x89PNG\x1a\n", 14)),
              AllOf(HasSubstr(surfacePath("obj_garbage", "m.obj") + ":2: "), HasSubstr("binary data in a text file")));
  ErrorKind kind{};
  EXPECT_THAT(surfaceError("obj_no_faces", "m.obj", verts, &kind),
              AllOf(HasSubstr(surfacePath("obj_no_faces", "m.obj") + ": "), HasSubstr("no triangles in the file")));
  EXPECT_EQ(kind, ErrorKind::Mesh);
}

// ------------------------------------------------------------------ STL

std::string cubeStlAscii() {
  std::string text = "solid cube\n";
  for (const auto& tri : cubeTriangles()) {
    text += "  facet normal 0 0 0\n    outer loop\n";
    for (uint32_t c : tri) {
      const Vec3d p = cubeCorner(c);
      text += "      vertex " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid cube\n";
}

void appendLittle32(std::string& bytes, uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::string cubeStlBinary() {
  // A header that starts like an ascii file: the size must decide.
  std::string bytes = "solid but actually binary";
  bytes.resize(80, ' ');
  appendLittle32(bytes, 12);
  for (const auto& tri : cubeTriangles()) {
    for (int k = 0; k < 3; ++k) appendLittle32(bytes, 0);  // normal
    for (uint32_t c : tri) {
      const Vec3d p = cubeCorner(c);
      for (int axis = 0; axis < 3; ++axis) appendLittle32(bytes, std::bit_cast<uint32_t>(float(p[axis])));
    }
    bytes.append(2, '\0');  // attribute byte count
  }
  return bytes;
}

TEST(SurfaceStl, AsciiCubeMergesCorners) {
  const auto dir = freshTempDir("stl_ascii");
  const TriangleSurface surface = readSurface(writeFile(dir, "cube.STL", cubeStlAscii()));
  expectUnitCube(surface);
}

TEST(SurfaceStl, BinaryCubeWithSolidHeaderIsDetectedBySize) {
  const auto dir = freshTempDir("stl_binary");
  const std::string bytes = cubeStlBinary();
  ASSERT_EQ(bytes.size(), 84u + 50u * 12u);
  const TriangleSurface surface = readSurface(writeFile(dir, "cube.stl", bytes));
  expectUnitCube(surface);
}

TEST(SurfaceStl, MalformedFiles) {
  EXPECT_THAT(surfaceError("stl_empty", "m.stl", ""),
              AllOf(HasSubstr(surfacePath("stl_empty", "m.stl") + ":1: "), HasSubstr("empty file")));
  std::string garbage(300, '\x55');
  EXPECT_THAT(surfaceError("stl_garbage", "m.stl", garbage),
              AllOf(HasSubstr(surfacePath("stl_garbage", "m.stl") + ": "),
                    HasSubstr("binary STL size mismatch: header declares 1431655765 triangles")));
  std::string cut = cubeStlBinary();
  cut.resize(cut.size() - 10);
  EXPECT_THAT(surfaceError("stl_cut", "m.stl", cut),
              AllOf(HasSubstr("binary STL size mismatch: header declares 12 triangles (684 bytes), file has 674 bytes")));
  std::string nanBinary = cubeStlBinary();
  const uint32_t nanBits = std::bit_cast<uint32_t>(std::numeric_limits<float>::quiet_NaN());
  std::memcpy(&nanBinary[84 + 50 * 3 + 12 + 4], &nanBits, 4);
  EXPECT_THAT(surfaceError("stl_nan_binary", "m.stl", nanBinary),
              AllOf(HasSubstr(surfacePath("stl_nan_binary", "m.stl") + ": "),
                    HasSubstr("triangle 3 (byte offset 246): non-finite vertex coordinate")));

  const std::string head = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  EXPECT_THAT(surfaceError("stl_two", "m.stl", head + "endloop\nendfacet\nendsolid\n"),
              AllOf(HasSubstr(surfacePath("stl_two", "m.stl") + ":6: "), HasSubstr("facet has 2 vertices, expected 3")));
  EXPECT_THAT(surfaceError("stl_truncated", "m.stl", head + "vertex 0 1 0\nendloop\n"),
              AllOf(HasSubstr(surfacePath("stl_truncated", "m.stl") + ":7: "),
                    HasSubstr("truncated file: missing 'endsolid'")));
  EXPECT_THAT(surfaceError("stl_nan", "m.stl", head + "vertex 0 -nan 0\n"),
              AllOf(HasSubstr(surfacePath("stl_nan", "m.stl") + ":6: "), HasSubstr("non-finite y coordinate '-nan'")));
  EXPECT_THAT(surfaceError("stl_word", "m.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertx 0 0 0\n"),
              AllOf(HasSubstr(surfacePath("stl_word", "m.stl") + ":4: "), HasSubstr("unexpected 'vertx' in ascii STL")));
  EXPECT_THAT(surfaceError("stl_short", "m.stl", "hello"),
              AllOf(HasSubstr(surfacePath("stl_short", "m.stl") + ": "), HasSubstr("not an STL file")));
}

// ------------------------------------------------------------------ PLY

TEST(SurfacePly, AsciiWithExtraPropertiesElementsAndQuads) {
  std::string text =
      "ply\n"
      "format ascii 1.0\n"
      "comment made by the test\n"
      "obj_info cube\n"
      "element vertex 8\n"
      "property float x\n"
      "property float nx\n"
      "property double y\n"
      "property list uchar int extra\n"
      "property float z\n"
      "property uchar red\n"
      "element face 6\n"
      "property list uchar int vertex_indices\n"
      "property int flags\n"
      "element edge 1\n"
      "property int vertex1\n"
      "property int vertex2\n"
      "end_header\n";
  for (uint32_t c = 0; c < 8; ++c) {
    const Vec3d p = cubeCorner(c);
    text += std::to_string(p.x) + " 0.5 " + std::to_string(p.y) + " 2 7 8 " + std::to_string(p.z) + " 255\n";
  }
  for (const auto& quad : kCubeQuads) {
    text += "4 " + std::to_string(quad[0]) + " " + std::to_string(quad[1]) + " " + std::to_string(quad[2]) + " " +
            std::to_string(quad[3]) + " 0\n";
  }
  text += "0 1\n";
  const auto dir = freshTempDir("ply_ascii");
  expectUnitCube(readSurface(writeFile(dir, "cube.ply", text)));
}

// Binary PLY writer for the fixtures; `big` picks the byte order.
struct PlyBytes {
  bool big = false;
  std::string bytes;
  void put(uint64_t raw, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t shift = 8 * (big ? size - 1 - i : i);
      bytes.push_back(static_cast<char>((raw >> shift) & 0xff));
    }
  }
  void f64(double v) { put(std::bit_cast<uint64_t>(v), 8); }
  void f32(float v) { put(std::bit_cast<uint32_t>(v), 4); }
  void i32(int32_t v) { put(static_cast<uint32_t>(v), 4); }
  void u8(uint8_t v) { put(v, 1); }
  void u16(uint16_t v) { put(v, 2); }
};

std::string binaryLittleCube() {
  PlyBytes out;
  out.bytes =
      "ply\r\n"  // CRLF header lines occur in the wild
      "format binary_little_endian 1.0\r\n"
      "element vertex 8\r\n"
      "property double x\r\n"
      "property double y\r\n"
      "property ushort quality\r\n"
      "property double z\r\n"
      "property list uchar int extra\r\n"
      "element face 6\r\n"
      "property uchar flag\r\n"
      "property list uchar int vertex_indices\r\n"
      "element material 1\r\n"
      "property float shininess\r\n"
      "end_header\n";
  for (uint32_t c = 0; c < 8; ++c) {
    const Vec3d p = cubeCorner(c);
    out.f64(p.x);
    out.f64(p.y);
    out.u16(1000);
    out.f64(p.z);
    out.u8(2);
    out.i32(-1);
    out.i32(-2);
  }
  for (const auto& quad : kCubeQuads) {
    out.u8(9);
    out.u8(4);
    for (uint32_t v : quad) out.i32(static_cast<int32_t>(v));
  }
  out.f32(0.25f);
  return out.bytes;
}

TEST(SurfacePly, BinaryLittleEndianDoubles) {
  const auto dir = freshTempDir("ply_le");
  expectUnitCube(readSurface(writeFile(dir, "cube.ply", binaryLittleCube())));
}

TEST(SurfacePly, BinaryBigEndianIntegerCoordinates) {
  PlyBytes out;
  out.big = true;
  out.bytes =
      "ply\nformat binary_big_endian 1.0\n"
      "element vertex 8\nproperty int x\nproperty int y\nproperty int z\n"
      "element face 12\nproperty list int uint vertex_index\n"
      "end_header\n";
  for (uint32_t c = 0; c < 8; ++c) {
    const Vec3d p = cubeCorner(c);
    for (int axis = 0; axis < 3; ++axis) out.i32(static_cast<int32_t>(p[axis]));
  }
  for (const auto& tri : cubeTriangles()) {
    out.i32(3);
    for (uint32_t v : tri) out.put(v, 4);
  }
  const auto dir = freshTempDir("ply_be");
  expectUnitCube(readSurface(writeFile(dir, "cube.PLY", out.bytes)));
}

TEST(SurfacePly, MalformedFiles) {
  const std::string asciiHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_THAT(surfaceError("ply_empty", "m.ply", ""),
              AllOf(HasSubstr(surfacePath("ply_empty", "m.ply") + ":1: "), HasSubstr("empty file")));
  EXPECT_THAT(surfaceError("ply_magic", "m.ply", "\x7f\x45LF garbage\n"),
              AllOf(HasSubstr(surfacePath("ply_magic", "m.ply") + ":1: "),
                    HasSubstr("not a PLY file: expected 'ply' on the first line")));
  EXPECT_THAT(surfaceError("ply_no_end", "m.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"),
              AllOf(HasSubstr(surfacePath("ply_no_end", "m.ply") + ":3: "),
                    HasSubstr("truncated header: no end_header")));
  EXPECT_THAT(surfaceError("ply_range", "m.ply", asciiHead + vertices + "3 0 1 3\n"),
              AllOf(HasSubstr(surfacePath("ply_range", "m.ply") + ":13: "),
                    HasSubstr("face 0: vertex index 3 out of range (3 vertices)")));
  EXPECT_THAT(surfaceError("ply_nan", "m.ply", asciiHead + "0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n"),
              AllOf(HasSubstr(surfacePath("ply_nan", "m.ply") + ":11: "),
                    HasSubstr("vertex 1: non-finite y coordinate")));
  EXPECT_THAT(surfaceError("ply_truncated", "m.ply", asciiHead + vertices + "3 0 1\n"),
              AllOf(HasSubstr(surfacePath("ply_truncated", "m.ply") + ":13: "),
                    HasSubstr("face 0: truncated file: data ends inside this element")));
  EXPECT_THAT(surfaceError("ply_extra", "m.ply", asciiHead + vertices + "3 0 1 2\n5\n"),
              AllOf(HasSubstr(surfacePath("ply_extra", "m.ply") + ":14: "),
                    HasSubstr("unexpected data after the last element")));
  EXPECT_THAT(surfaceError("ply_type", "m.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n"),
              AllOf(HasSubstr(surfacePath("ply_type", "m.ply") + ":4: "), HasSubstr("unknown property type 'real'")));
  EXPECT_THAT(surfaceError("ply_no_list", "m.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty int a\nend_header\n"),
              AllOf(HasSubstr(surfacePath("ply_no_list", "m.ply") + ":7: "),
                    HasSubstr("face element lacks a 'vertex_indices' list property")));
  EXPECT_THAT(surfaceError("ply_no_z", "m.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n"),
              AllOf(HasSubstr(surfacePath("ply_no_z", "m.ply") + ":3: "),
                    HasSubstr("vertex element lacks an x, y or z property")));

  std::string cut = binaryLittleCube();
  cut.resize(cut.size() - 10);  // the material and part of the last face
  EXPECT_THAT(surfaceError("ply_cut", "m.ply", cut),
              AllOf(HasSubstr(surfacePath("ply_cut", "m.ply") + ": face 5 (byte offset "),
                    HasSubstr("truncated file: data ends inside this element")));
  std::string badIndex = binaryLittleCube();
  // The last face's last index sits just before the material's 4 bytes.
  const int32_t nine = 9;
  std::memcpy(&badIndex[badIndex.size() - 8], &nine, 4);
  EXPECT_THAT(surfaceError("ply_bad_index", "m.ply", badIndex),
              AllOf(HasSubstr(surfacePath("ply_bad_index", "m.ply") + ": face 5 (byte offset "),
                    HasSubstr("vertex index 9 out of range (8 vertices)")));
}

// A header count far beyond what the file can hold is a truncated file, found
// before anything is reserved for it (this one asked for 96 GB).
TEST(SurfacePly, CountLargerThanTheFileIsATruncatedFile) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii = head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  ErrorKind kind{};
  EXPECT_EQ(surfaceError("ply_huge", "m.ply", ascii, &kind),
            surfacePath("ply_huge", "m.ply") +
                ":3: truncated file: element 'vertex' declares 4000000000 entries, but the 26 bytes after the "
                "header have room for at most 4");
  EXPECT_EQ(kind, ErrorKind::Parse);

  // Binary: 12 bytes per vertex, so the 3 vertices written fit and the
  // 4000000000 declared do not; the face is counted after the vertices.
  PlyBytes out;
  out.bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4000000000\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 9; ++i) out.f32(float(i == 3 || i == 7));
  out.u8(3);
  for (int32_t v = 0; v < 3; ++v) out.i32(v);
  EXPECT_EQ(surfaceError("ply_huge_binary", "m.ply", out.bytes),
            surfacePath("ply_huge_binary", "m.ply") +
                ":7: truncated file: element 'face' declares 4000000000 entries, but the 49 bytes after the "
                "header have room for at most 13");
}

// An element with no properties takes no bytes, so its count bounds nothing:
// this one looped four billion times.
TEST(SurfacePly, ElementWithoutPropertiesMustBeEmpty) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element junk 4000000000\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(surfaceError("ply_junk", "m.ply", text),
            surfacePath("ply_junk", "m.ply") + ":7: element 'junk' declares 4000000000 entries but has no properties");
  // Zero entries of a property-less element are harmless and still accepted.
  std::string empty = text;
  empty.replace(empty.find("junk 4000000000"), 15, "junk 0");
  const auto dir = freshTempDir("ply_junk_empty");
  EXPECT_EQ(readSurface(writeFile(dir, "m.ply", empty)).triangles.size(), 1u);
}

TEST(SurfaceFiles, UnknownExtensionListsSupportedOnes) {
  ErrorKind kind{};
  EXPECT_THAT(surfaceError("ext", "m.off", "OFF\n", &kind),
              AllOf(HasSubstr(surfacePath("ext", "m.off") + ": "),
                    HasSubstr("unknown surface extension '.off' (supported: .obj, .stl, .ply)")));
  EXPECT_EQ(kind, ErrorKind::Usage);
  EXPECT_THAT(errorMessage([] { readSurface("/nonexistent_csmfrac/cube.obj"); }),
              AllOf(HasSubstr("/nonexistent_csmfrac/cube.obj: "), HasSubstr("cannot open file")));
}

}  // namespace
}  // namespace csmfrac
