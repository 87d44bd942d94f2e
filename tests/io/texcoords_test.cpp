// Texture coordinates: the OBJ reader's "vt", TexcoordSource carrying an
// input UV atlas through TetGen and through cuts onto the outer faces, box
// mapping that is never mirrored on the rest, and the OBJ and GLB writers,
// the frame reader and the validator with UVs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <string>

#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/scene.hpp"
#include "csmfrac/world.hpp"
#include "glb_test_support.hpp"
#include "io/tinygltf.hpp"
#include "io_test_support.hpp"
#include "mesh/surface_normals.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

const std::string kTexturedBar = std::string(CSMFRAC_SOURCE_DIR) + "/scenes/textured_bar.json";

// Twice the signed area of a UV triangle: positive when it winds as the
// face does seen from outside (the texture not mirrored).
float uvArea2(const TexCoord* uv) {
  return (uv[1][0] - uv[0][0]) * (uv[2][1] - uv[0][1]) - (uv[2][0] - uv[0][0]) * (uv[1][1] - uv[0][1]);
}

// The UV data/textured_bar.obj gives a point on face k of the 2 x 0.4 x 0.4
// bar: face k's island of the 3 x 2 atlas, affine in the point (the face is
// a rectangle mapped onto a square). The faces in the file's order: x = 0,
// x = 2, y = 0, y = 0.4, z = 0, z = 0.4, each quad's corners at (s, t) =
// (0,0), (1,0), (1,1), (0,1).
TexCoord atlasUv(int face, const Vec3f& p) {
  const float L = 2.0f, W = 0.4f;
  float s = 0, t = 0;
  switch (face) {
    case 0: s = p.z / W, t = p.y / W; break;             // 0 4 6 2: z, then y
    case 1: s = p.y / W, t = p.z / W; break;             // 1 3 7 5
    case 2: s = p.x / L, t = p.z / W; break;             // 0 1 5 4
    case 3: s = p.z / W, t = p.x / L; break;             // 2 6 7 3
    case 4: s = p.y / W, t = p.x / L; break;             // 0 2 3 1
    default: s = p.x / L, t = p.y / W; break;            // 4 5 7 6
  }
  return {(float(face % 3) + 0.02f + 0.96f * s) / 3.0f, (float(face / 3) + 0.02f + 0.96f * t) / 2.0f};
}

// Which face of the bar a rest-space triangle lies on, or -1.
int barFace(const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const float eps = 1e-5f;
  auto all = [&](int axis, float value) {
    return std::fabs(a[axis] - value) < eps && std::fabs(b[axis] - value) < eps && std::fabs(c[axis] - value) < eps;
  };
  const float far[3] = {2.0f, 0.4f, 0.4f};
  for (int axis = 0; axis < 3; ++axis) {
    if (all(axis, 0.0f)) return 2 * axis;
    if (all(axis, far[axis])) return 2 * axis + 1;
  }
  return -1;
}

struct UvCheck {
  float worstOuterError = 0.0f;
  std::size_t outer = 0, crack = 0, mirrored = 0, outsideUnitSquare = 0;
};

UvCheck checkBarUvs(const World& world, const std::vector<TexCoord>& uv) {
  UvCheck check;
  const BoundarySurface& s = world.surface();
  const auto rest = world.restPositions();
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const Tri& t = s.triangles[i];
    const TexCoord* corner = &uv[3 * i];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 2; ++j)
        if (!(corner[k][std::size_t(j)] >= -1e-5f && corner[k][std::size_t(j)] <= 1.0f + 1e-5f)) ++check.outsideUnitSquare;
    if (s.tags[i] == FaceTag::Crack) {
      ++check.crack;
      // A sliver's UV area may round to 0; a mirrored face's is clearly negative.
      if (uvArea2(corner) < -1e-9f) ++check.mirrored;
      continue;
    }
    ++check.outer;
    const int face = barFace(rest[t[0]], rest[t[1]], rest[t[2]]);
    EXPECT_GE(face, 0) << "outer triangle " << i << " is on no face of the bar";
    if (face < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const TexCoord want = atlasUv(face, rest[t[std::size_t(k)]]);
      for (int j = 0; j < 2; ++j)
        check.worstOuterError =
            std::max(check.worstOuterError, std::fabs(corner[k][std::size_t(j)] - want[std::size_t(j)]));
    }
  }
  return check;
}

TEST(ObjTexcoords, TheReaderKeepsEachCornersVt) {
  const auto dir = test::freshTempDir("obj_vt");
  const std::string path = test::writeFile(dir, "t.obj",
                                           "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                           "vt 0.1 0.2\nvt 0.3\nvt 0.5 0.6 0\n"
                                           "f 1 3 2\n"                   // none
                                           "f 1/1 2/2 4/3\n"             // v/vt
                                           "f 2/-1/1 3/-2/1 4/-3/1\n"    // v/vt/vn, negative
                                           "f 1//1 4//1 3//1\n");        // v//vn: none
  const TriangleSurface s = readSurface(path);
  ASSERT_EQ(s.texcoords.size(), 3u);
  EXPECT_EQ(s.texcoords[1], (TexCoord{0.3f, 0.0f}));  // "vt u": v is 0
  ASSERT_EQ(s.triangleTexcoords.size(), 4u);
  EXPECT_EQ(s.triangleTexcoords[0], (Tri{kInvalidIndex, kInvalidIndex, kInvalidIndex}));
  EXPECT_EQ(s.triangleTexcoords[1], (Tri{0, 1, 2}));
  EXPECT_EQ(s.triangleTexcoords[2], (Tri{2, 1, 0}));
  EXPECT_EQ(s.triangleTexcoords[3], (Tri{kInvalidIndex, kInvalidIndex, kInvalidIndex}));

  // Without any vt in a face, there is no per-triangle list at all.
  EXPECT_TRUE(readSurface(test::writeFile(dir, "plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n"))
                  .triangleTexcoords.empty());
}

TEST(ObjTexcoords, BadTextureCoordinatesNameTheLine) {
  const auto dir = test::freshTempDir("obj_vt_bad");
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  auto message = [&](const std::string& name, const std::string& tail) {
    const std::string path = test::writeFile(dir, name, head + tail);
    return test::errorMessage([&] { (void)readSurface(path); });
  };
  EXPECT_EQ(message("a.obj", "vt 0 0\nf 1/1 2/9 3/1\n"),
            (dir / "a.obj").string() + ":5: texture coordinate index 9 out of range (the file has 1 texture coordinates)");
  EXPECT_EQ(message("b.obj", "vt 0 0\nf 1/1 2/-2 3/1\n"),
            (dir / "b.obj").string() + ":5: texture coordinate index -2 out of range (1 texture coordinates so far)");
  EXPECT_EQ(message("c.obj", "vt 0 0 0 0\n"),
            (dir / "c.obj").string() + ":4: texture coordinate line has 4 values, expected \"vt u [v [w]]\"");
  EXPECT_NE(message("d.obj", "vt 0 nan\n").find("d.obj:4: "), std::string::npos);
  EXPECT_EQ(message("f.obj", "vt 1e39 0\n"), (dir / "f.obj").string() +
                                                 ":4: texture coordinate out of range (at most 3.4e38 in size, a float's limit)");
  EXPECT_EQ(message("e.obj", "vt 0 0\nf 1/0 2/1 3/1\n"),
            (dir / "e.obj").string() + ":5: texture coordinate index 0 out of range (OBJ indices start at 1)");
}

// A PLY's per-vertex UVs (s/t, u/v or texture_u/texture_v) are each corner's.
TEST(PlyTexcoords, PerVertexUvsAreEachCornersAndBadOnesNameTheElement) {
  const auto dir = test::freshTempDir("ply_uv");
  auto ply = [&](const std::string& name, const char* u, const char* v, const std::string& firstUv) {
    return test::writeFile(dir, name,
                           std::string("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                       "property float z\nproperty float ") + u + "\nproperty float " + v +
                               "\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 0 " + firstUv + "\n1 0 0 1 0\n0 1 0 0 1\n0 0 1 1 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  };
  for (const auto& [u, v] : {std::pair{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}}) {
    const TriangleSurface s = readSurface(ply(std::string(u) + ".ply", u, v, "0.25 0.5"));
    ASSERT_EQ(s.texcoords.size(), 4u) << u;
    EXPECT_EQ(s.texcoords[0], (TexCoord{0.25f, 0.5f}));
    EXPECT_EQ(s.triangleTexcoords, s.triangles);
  }
  // Only one of the pair: no UVs (and the value is not even looked at).
  EXPECT_TRUE(readSurface(ply("half.ply", "s", "nx", "nan 0")).triangleTexcoords.empty());
  EXPECT_NE(test::errorMessage([&] { (void)readSurface(ply("bad.ply", "s", "t", "1e39 0")); })
                .find("s texture coordinate out of range"),
            std::string::npos);
}

// The textured bar: its atlas reaches every outer face TetGen made, before
// and after it breaks, exactly (to float rounding); crack faces are
// box-mapped, inside the unit square, never mirrored.
TEST(Texcoords, TheInputAtlasReachesEveryOuterFaceBeforeAndAfterCuts) {
  const Scene scene = loadScene(kTexturedBar);
  TriangleSurface input;
  World world = makeSceneWorld(scene, nullptr, &input);
  ASSERT_EQ(input.triangles.size(), 12u);
  const TexcoordSource source(world.restPositions(), input);
  ASSERT_TRUE(source.hasInputUvs());
  std::vector<TexCoord> uv;
  source.assign(world.surface(), world.restPositions(), uv);
  UvCheck before = checkBarUvs(world, uv);
  EXPECT_GT(before.outer, 100u);  // TetGen split the 12 input triangles
  EXPECT_EQ(before.crack, 0u);
  EXPECT_LT(before.worstOuterError, 2e-6f);

  // The UVs (like the surface) change only when the topology does.
  const uint64_t version = world.topologyVersion();
  world.stepFrame();
  ASSERT_EQ(world.fractureEvents(), 0u);
  EXPECT_EQ(world.topologyVersion(), version);
  for (int frame = 1; frame < scene.frames && world.pieceCount() < 2; ++frame) world.stepFrame();
  ASSERT_GE(world.pieceCount(), 2u);
  EXPECT_GT(world.topologyVersion(), version);
  source.assign(world.surface(), world.restPositions(), uv);
  const UvCheck after = checkBarUvs(world, uv);
  EXPECT_GT(after.crack, 20u);
  EXPECT_GT(after.outer, before.outer);  // the cut split outer faces too
  EXPECT_LT(after.worstOuterError, 2e-6f);
  EXPECT_EQ(after.mirrored, 0u);
  EXPECT_EQ(after.outsideUnitSquare, 0u);
}

// A long box whose faces' UVs are not one linear map per flat side: its
// +z side is two islands split along the diagonal (a seam inside a plane),
// its -z side a trapezoid. TetGen merges coplanar facets unless told not to;
// with UVs it is told (M), so every outer face lies inside one input
// triangle and takes that triangle's UVs exactly, under the default
// switches (without M, 7 of the 8 faces on each of those sides straddle
// the diagonal and corners are off by up to 0.6).
TEST(Texcoords, AFlatSideWithASeamOrATrapezoidKeepsItsUvs) {
  const auto dir = test::freshTempDir("texcoords_seam");
  std::string obj = "v 0 0 0\nv 5 0 0\nv 0 1 0\nv 5 1 0\nv 0 0 1\nv 5 0 1\nv 0 1 1\nv 5 1 1\n";
  // +z (4 5 7 6): two islands; -z (0 2 3 1): a trapezoid; the rest one square.
  obj += "vt 0 0\nvt 0.4 0\nvt 0.4 0.4\nvt 0.6 0.6\nvt 1 1\nvt 0.6 1\n";  // 1-6
  obj += "vt 0 0.5\nvt 0.3 0.5\nvt 0.2 1\nvt 0.1 1\n";                      // 7-10
  obj += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";                                // 11-14
  obj += "f 5/1 6/2 8/3\nf 5/4 8/5 7/6\n";
  obj += "f 1/7 3/8 4/9\nf 1/7 4/9 2/10\n";
  for (const char* quad : {"1 5 7 3", "2 4 8 6", "1 2 6 5", "3 7 8 4"}) {
    int v[4];
    std::sscanf(quad, "%d %d %d %d", &v[0], &v[1], &v[2], &v[3]);
    obj += "f " + std::to_string(v[0]) + "/11 " + std::to_string(v[1]) + "/12 " + std::to_string(v[2]) + "/13 " +
           std::to_string(v[3]) + "/14\n";
  }
  const std::string path = test::writeFile(dir, "long.obj", obj);
  const TriangleSurface input = readSurface(path);
  World world(buildTetMesh(tetrahedralize(input, kDefaultTetGenSwitches), 1000.0), WorldSettings{});
  const TexcoordSource source(world.restPositions(), input);

  // The reference, found without the grid: the input triangle that holds
  // all three corners of a face, and its UVs there.
  auto check = [&](const BoundarySurface& s, std::span<const Vec3f> rest) {
    std::vector<TexCoord> uv;
    source.assign(s, rest, uv);
    std::size_t straddling = 0, outer = 0;
    float worst = 0.0f;
    for (std::size_t i = 0; i < s.triangles.size(); ++i) {
      if (s.tags[i] != FaceTag::Surface) continue;
      ++outer;
      std::size_t holder = input.triangles.size();
      for (std::size_t t = 0; t < input.triangles.size() && holder == input.triangles.size(); ++t) {
        const Vec3f a = input.points[input.triangles[t][0]].cast<float>(), b = input.points[input.triangles[t][1]].cast<float>(),
                    c = input.points[input.triangles[t][2]].cast<float>();
        const Vec3f n = normalized(cross(b - a, c - a));
        bool inside = true;
        for (uint32_t v : s.triangles[i]) {
          const Vec3f p = rest[v];
          inside = inside && std::fabs(dot(p - a, n)) < 1e-5f && dot(cross(b - a, p - a), n) > -1e-5f &&
                   dot(cross(c - b, p - b), n) > -1e-5f && dot(cross(a - c, p - c), n) > -1e-5f;
        }
        if (inside) holder = t;
      }
      if (holder == input.triangles.size()) {
        ++straddling;
        continue;
      }
      const Tri& in = input.triangles[holder];
      const Vec3f a = input.points[in[0]].cast<float>(), b = input.points[in[1]].cast<float>(),
                  c = input.points[in[2]].cast<float>();
      const float area = norm(cross(b - a, c - a));
      for (std::size_t k = 0; k < 3; ++k) {
        const Vec3f p = rest[s.triangles[i][k]];
        const float wa = norm(cross(b - p, c - p)) / area, wb = norm(cross(c - p, a - p)) / area, wc = 1.0f - wa - wb;
        for (std::size_t j = 0; j < 2; ++j) {
          const float want = wa * input.texcoords[input.triangleTexcoords[holder][0]][j] +
                             wb * input.texcoords[input.triangleTexcoords[holder][1]][j] +
                             wc * input.texcoords[input.triangleTexcoords[holder][2]][j];
          worst = std::max(worst, std::fabs(uv[3 * i + k][j] - want));
        }
      }
    }
    EXPECT_GT(outer, 24u);  // TetGen added boundary points: not the 12 input triangles
    EXPECT_EQ(straddling, 0u);
    EXPECT_LT(worst, 1e-5f);
  };
  check(world.surface(), world.restPositions());
}

// Box mapping alone (no input UVs): every face projected onto the plane it
// faces most, inside the unit square, and wound as the face is.
TEST(Texcoords, BoxMappingCoversTheBoundsAndIsNeverMirrored) {
  const TetMesh mesh = test::gridBox({-1, 2, 0}, {2, 1, 0.5}, 4, 2, 1);
  BoundarySurface s = extractBoundary(mesh);
  const TexcoordSource source(mesh.restPos);
  EXPECT_FALSE(source.hasInputUvs());
  std::vector<TexCoord> uv;
  source.assign(s, mesh.restPos, uv);
  ASSERT_EQ(uv.size(), 3 * s.triangles.size());
  float lo = 1e9f, hi = -1e9f;
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    EXPECT_GT(uvArea2(&uv[3 * i]), 0.0f) << "triangle " << i;
    for (int k = 0; k < 3; ++k) {
      lo = std::min({lo, uv[3 * i + std::size_t(k)][0], uv[3 * i + std::size_t(k)][1]});
      hi = std::max({hi, uv[3 * i + std::size_t(k)][0], uv[3 * i + std::size_t(k)][1]});
    }
  }
  EXPECT_FLOAT_EQ(lo, 0.0f);
  EXPECT_FLOAT_EQ(hi, 1.0f);  // the longest side, 2, spans the texture
}

// Corners of one vertex with different UVs (a seam) stay apart; equal ones merge.
TEST(Texcoords, DistinctCornersKeepASeamApart) {
  BoundarySurface s;
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<Vec3f> normals(6, Vec3f{0, 0, 1});
  const std::vector<TexCoord> same = {{0, 0}, {1, 0}, {1, 1}, {0, 0}, {1, 1}, {0, 1}};
  std::vector<TexCoord> seam = same;
  seam[3] = {0.5f, 0.0f};  // vertex 0 in the second triangle
  EXPECT_EQ(distinctCorners(s, normals, same).vertex.size(), 4u);
  const ShadedCorners split = distinctCorners(s, normals, seam);
  EXPECT_EQ(split.vertex.size(), 5u);
  EXPECT_EQ(split.uv.size(), 5u);
  EXPECT_EQ(split.uv[split.corner[3]], (TexCoord{0.5f, 0.0f}));
  EXPECT_EQ(distinctCorners(s, normals).uv.size(), 0u);
}

// The OBJ's vt and the GLB's TEXCOORD_0 hold the UVs given, and read back.
TEST(Texcoords, ObjAndGlbCarryTheUvsAndReadBack) {
  const Scene scene = loadScene(kTexturedBar);
  TriangleSurface input;
  World world = makeSceneWorld(scene, nullptr, &input);
  for (int frame = 0; frame < scene.frames && world.pieceCount() < 2; ++frame) world.stepFrame();
  std::vector<TexCoord> uv;
  TexcoordSource(world.restPositions(), input).assign(world.surface(), world.restPositions(), uv);

  const auto dir = test::freshTempDir("texcoords_round_trip");
  const std::string obj = test::writeFile(dir, "s.obj", surfaceObjText(world.surface(), world.positions(), "", "", true, uv));
  const SurfaceFrame frame = readSurfaceFrame(obj);
  ASSERT_EQ(frame.uv.size(), uv.size());
  // The OBJ groups faces by piece: match them by their corners' positions.
  auto key = [](std::span<const Vec3f> pos, const Tri& t) {
    std::array<long, 9> k{};  // to 0.1 mm: the OBJ prints 7 digits
    for (std::size_t c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) k[3 * c + std::size_t(a)] = std::lround(double(pos[t[c]][a]) * 1e4);
    return k;
  };
  std::map<std::array<long, 9>, std::size_t> written;
  for (std::size_t i = 0; i < world.surface().triangles.size(); ++i)
    written[key(world.positions(), world.surface().triangles[i])] = i;
  float worst = 0.0f;
  std::size_t matched = 0;
  for (std::size_t i = 0; i < frame.surface.triangles.size(); ++i) {
    const auto it = written.find(key(frame.positions, frame.surface.triangles[i]));
    if (it == written.end()) continue;
    ++matched;
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t j = 0; j < 2; ++j)
        worst = std::max(worst, std::fabs(frame.uv[3 * i + c][j] - uv[3 * it->second + c][j]));
  }
  // A position on a rounding boundary may not match; nearly all do.
  EXPECT_GT(matched, frame.surface.triangles.size() * 9 / 10);
  EXPECT_LE(worst, 6e-7f);  // six decimals
  EXPECT_TRUE(readSurfaceFrame(test::writeFile(dir, "n.obj", surfaceObjText(world.surface(), world.positions(), "", "")))
                  .uv.empty());

  const std::string glb = surfaceGlb(world.surface(), world.positions(), "", uv);
  EXPECT_EQ(glbProblem(glb), "");
  tinygltf::Model model;
  ASSERT_TRUE(test::loadGlb(glb, model));
  std::size_t primitives = 0;
  float lo = 1e9f, hi = -1e9f;
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      ++primitives;
      ASSERT_TRUE(p.attributes.count("TEXCOORD_0"));
      const tinygltf::Accessor& a = model.accessors[std::size_t(p.attributes.at("TEXCOORD_0"))];
      EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC2);
      EXPECT_EQ(a.count, model.accessors[std::size_t(p.attributes.at("POSITION"))].count);
      const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
      const float* data = reinterpret_cast<const float*>(model.buffers[0].data.data() + v.byteOffset + a.byteOffset);
      for (std::size_t k = 0; k < 2 * a.count; ++k) lo = std::min(lo, data[k]), hi = std::max(hi, data[k]);
    }
  EXPECT_EQ(primitives, 4u);  // two pieces, each with outer and crack faces
  EXPECT_GE(lo, 0.0f);
  EXPECT_LE(hi, 1.0f);
  // glTF's v is OBJ's upside down: every GLB (u, v) is an OBJ (u, 1 - v).
  std::set<std::pair<long, long>> objUv;
  for (const TexCoord& t : uv) objUv.insert({std::lround(t[0] * 1e5f), std::lround((1.0f - t[1]) * 1e5f)});
  std::size_t found = 0, total = 0;
  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      const tinygltf::Accessor& a = model.accessors[std::size_t(p.attributes.at("TEXCOORD_0"))];
      const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
      const float* data = reinterpret_cast<const float*>(model.buffers[0].data.data() + v.byteOffset + a.byteOffset);
      for (std::size_t k = 0; k < a.count; ++k, ++total)
        found += objUv.count({std::lround(data[2 * k] * 1e5f), std::lround(data[2 * k + 1] * 1e5f)});
    }
  EXPECT_EQ(found, total);
}

TEST(Texcoords, TheValidatorChecksTexcoordsAndVertexAlignment) {
  const TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1);
  BoundarySurface s = extractBoundary(mesh);
  s.piece.assign(s.triangles.size(), 0);
  std::vector<TexCoord> uv;
  TexcoordSource(mesh.restPos).assign(s, mesh.restPos, uv);
  const std::string good = surfaceGlb(s, mesh.restPos, "", uv);
  ASSERT_EQ(glbProblem(good), "");
  uint32_t jsonLength = 0;
  std::memcpy(&jsonLength, good.data() + 12, 4);
  const nlohmann::json json = nlohmann::json::parse(good.substr(20, jsonLength));
  const std::string bin = good.substr(28 + jsonLength);
  const std::size_t ta = json["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"].get<std::size_t>();
  auto damaged = [&](const std::function<void(nlohmann::json&, std::string&)>& change) {
    nlohmann::json j = json;
    std::string b = bin;
    change(j, b);
    std::string text = j.dump();
    text.resize((text.size() + 3) / 4 * 4, ' ');
    auto word = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    std::string out = "glTF" + word(2) + word(0) + word(uint32_t(text.size())) + word(0x4E4F534A) + text +
                      word(uint32_t(b.size())) + word(0x004E4942) + b;
    out.replace(8, 4, word(uint32_t(out.size())));
    return glbProblem(out);
  };
  EXPECT_EQ(damaged([](nlohmann::json&, std::string&) {}), "");
  const std::string what = "mesh 0 primitive 0 TEXCOORD_0 (accessor " + std::to_string(ta) + ")";
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string&) { j["accessors"][ta]["type"] = "SCALAR"; }),
            what + " is not float or normalized unsigned VEC2");
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string&) {
              j["accessors"][ta]["componentType"] = 5123;  // unsigned short, not normalized
            }),
            what + " is not float or normalized unsigned VEC2");
  // Normalized unsigned bytes are allowed, but a vertex attribute starts on 4 bytes.
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string&) {
              j["accessors"][ta]["componentType"] = 5121;
              j["accessors"][ta]["normalized"] = true;
              j["accessors"][ta]["byteOffset"] = 2;
            }),
            what + " is not aligned to 4 bytes, as a vertex attribute must be");
  // Packed 2-byte elements (no byteStride) stride by 2: not aligned either.
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string&) {
              j["accessors"][ta]["componentType"] = 5121;
              j["accessors"][ta]["normalized"] = true;
            }),
            what + " is not aligned to 4 bytes, as a vertex attribute must be");
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string&) {
              j["accessors"][ta]["componentType"] = 5121;
              j["accessors"][ta]["normalized"] = true;
              j["bufferViews"][j["accessors"][ta]["bufferView"].get<std::size_t>()]["byteStride"] = 4;
            }),
            "");
  EXPECT_EQ(damaged([&](nlohmann::json& j, std::string& b) {
              const std::size_t at = j["bufferViews"][j["accessors"][ta]["bufferView"].get<std::size_t>()]
                                         .value("byteOffset", std::size_t(0));
              const float nan = std::nanf("");
              std::memcpy(b.data() + at + 4, &nan, 4);
            }),
            "mesh 0 primitive 0 TEXCOORD_0 texture coordinate 0 is not finite");
}

// output.uv (default true) writes vt into the run's surface OBJs; false leaves them out.
TEST(Texcoords, TheSceneSwitchTurnsUvsOff) {
  const auto dir = test::freshTempDir("texcoords_switch");
  for (const bool on : {true, false}) {
    const Scene scene = loadScene(kTexturedBar, {"frames=2", "output.every=2", std::string("output.uv=") + (on ? "true" : "false")});
    RunOptions options;
    options.outDir = (dir / (on ? "on" : "off")).string();
    (void)runScene(scene, options);
    std::ifstream in(options.outDir + "/frames/surface_00002.obj");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("\nvt ") != std::string::npos, on);
    const std::string glb = [&] {
      std::ifstream g(options.outDir + "/frames/surface_00002.glb", std::ios::binary);
      return std::string((std::istreambuf_iterator<char>(g)), std::istreambuf_iterator<char>());
    }();
    EXPECT_EQ(glbProblem(glb), "");
    EXPECT_EQ(glb.find("TEXCOORD_0") != std::string::npos, on);
  }
}

}  // namespace
}  // namespace csmfrac
