// Binary glTF 2.0 of a boundary surface (DESIGN.md §4, docs/output.md): one
// node and mesh per piece, named piece_<id>; in each mesh up to two
// triangle primitives, the outer faces (material "surface") and the crack
// faces (material "fracture"), sharing the piece's POSITION, NORMAL and
// (where there are UVs) TEXCOORD_0 accessors. Normals are the renderer's (mesh/surface_normals.hpp), so
// Blender or a game engine shades a piece as `csmfrac render` does. The
// model is built with TinyGLTF and written as GLB.
#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "io/tinygltf.hpp"
#include "mesh/surface_normals.hpp"

namespace csmfrac {

namespace {

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// Appends `bytes` to the buffer at a 4-byte boundary; returns its view.
int addView(tinygltf::Model& model, const void* bytes, std::size_t size, int target) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  data.resize((data.size() + 3) / 4 * 4, 0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = size;
  view.target = target;
  const unsigned char* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + size);
  model.bufferViews.push_back(view);
  return int(model.bufferViews.size() - 1);
}

int addAccessor(tinygltf::Model& model, int view, int componentType, int type, std::size_t count) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.type = type;
  a.count = count;
  model.accessors.push_back(a);
  return int(model.accessors.size() - 1);
}

tinygltf::Material material(const std::string& name, const std::array<double, 4>& color) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {color[0], color[1], color[2], color[3]};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.8;
  return m;
}

// One piece's mesh and node: its distinct corners, numbered from 0 in order
// of first use (`local` is all unset on entry and on return), and its outer
// and crack triangles as two primitives.
void addPiece(tinygltf::Model& model, tinygltf::Scene& scene, uint32_t id, const std::vector<uint32_t>& tris,
              const BoundarySurface& surface, std::span<const Vec3f> positions, const ShadedCorners& corners,
              std::vector<uint32_t>& local) {
  std::vector<float> pos, nrm, tex;
  std::vector<uint32_t> used;
  const bool withUv = !corners.uv.empty();
  std::array<std::vector<uint32_t>, 2> indices;  // outer, crack
  for (uint32_t i : tris)
    for (int c = 0; c < 3; ++c) {
      const uint32_t k = corners.corner[3 * i + uint32_t(c)];
      if (local[k] == std::numeric_limits<uint32_t>::max()) {
        local[k] = uint32_t(used.size());
        used.push_back(k);
        const Vec3f& x = positions[corners.vertex[k]];
        // A face of no area has no direction; glTF wants unit normals.
        const Vec3f n = squaredNorm(corners.normal[k]) > 0.0f ? corners.normal[k] : Vec3f{0.0f, 0.0f, 1.0f};
        pos.insert(pos.end(), {x.x, x.y, x.z});
        nrm.insert(nrm.end(), {n.x, n.y, n.z});
        // glTF's v runs down the image from its top, OBJ's (and ours) up from its bottom.
        if (withUv) tex.insert(tex.end(), {corners.uv[k][0], 1.0f - corners.uv[k][1]});
      }
      indices[surface.tags[i] == FaceTag::Crack].push_back(local[k]);
    }
  for (uint32_t k : used) local[k] = std::numeric_limits<uint32_t>::max();

  const std::size_t count = used.size();
  const int posAccessor = addAccessor(model, addView(model, pos.data(), pos.size() * sizeof(float), kArrayBuffer),
                                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count);
  tinygltf::Accessor& pa = model.accessors[std::size_t(posAccessor)];
  pa.minValues.assign(3, std::numeric_limits<double>::infinity());
  pa.maxValues.assign(3, -std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < count; ++v)
    for (int a = 0; a < 3; ++a) {
      pa.minValues[std::size_t(a)] = std::min(pa.minValues[std::size_t(a)], double(pos[3 * v + std::size_t(a)]));
      pa.maxValues[std::size_t(a)] = std::max(pa.maxValues[std::size_t(a)], double(pos[3 * v + std::size_t(a)]));
    }
  const int nrmAccessor = addAccessor(model, addView(model, nrm.data(), nrm.size() * sizeof(float), kArrayBuffer),
                                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count);
  const int texAccessor =
      withUv ? addAccessor(model, addView(model, tex.data(), tex.size() * sizeof(float), kArrayBuffer),
                           TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, count)
             : -1;
  tinygltf::Mesh mesh;
  mesh.name = "piece_" + std::to_string(id);
  for (int kind = 0; kind < 2; ++kind) {
    if (indices[std::size_t(kind)].empty()) continue;
    const std::vector<uint32_t>& idx = indices[std::size_t(kind)];
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = posAccessor;
    prim.attributes["NORMAL"] = nrmAccessor;
    if (withUv) prim.attributes["TEXCOORD_0"] = texAccessor;
    prim.indices = addAccessor(model, addView(model, idx.data(), idx.size() * sizeof(uint32_t), kElementArrayBuffer),
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
    prim.material = kind;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    mesh.primitives.push_back(prim);
  }
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = mesh.name;
  node.mesh = int(model.meshes.size() - 1);
  node.extras = tinygltf::Value(tinygltf::Value::Object{{"piece_id", tinygltf::Value(int(id))}});
  model.nodes.push_back(node);
  scene.nodes.push_back(int(model.nodes.size() - 1));
}

}  // namespace

std::string surfaceGlb(const BoundarySurface& surface, std::span<const Vec3f> positions, const std::string& comment,
                       std::span<const TexCoord> uv) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "csmfrac";
  if (!comment.empty())
    model.asset.extras = tinygltf::Value(tinygltf::Value::Object{{"comment", tinygltf::Value(comment)}});
  model.buffers.resize(1);
  // The colours of materials.mtl (surfaceMtlText).
  model.materials.push_back(material("surface", {0.70, 0.72, 0.78, 1.0}));
  model.materials.push_back(material("fracture", {0.85, 0.35, 0.20, 1.0}));

  NormalScratch scratch;
  std::vector<Vec3f> normals;
  cornerNormals(positions, surface, kDefaultCreaseDegrees, true, scratch, normals);
  const ShadedCorners corners = distinctCorners(surface, normals, uv);

  // Triangles of each piece, in ascending id order.
  std::map<uint32_t, std::vector<uint32_t>> byPiece;
  for (uint32_t i = 0; i < surface.triangles.size(); ++i) byPiece[surface.piece[i]].push_back(i);
  tinygltf::Scene scene;
  scene.name = "csmfrac";  // (TinyGLTF would write a scene with no properties as null)
  std::vector<uint32_t> local(corners.vertex.size(), std::numeric_limits<uint32_t>::max());
  for (const auto& [id, tris] : byPiece) addPiece(model, scene, id, tris, surface, positions, corners, local);
  model.buffers[0].data.resize((model.buffers[0].data.size() + 3) / 4 * 4, 0);
  if (model.buffers[0].data.empty()) model.buffers.clear();  // no surface: a buffer may not be empty
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw Error(ErrorKind::Io, "glTF: TinyGLTF could not write the model");
  return out.str();
}

}  // namespace csmfrac
