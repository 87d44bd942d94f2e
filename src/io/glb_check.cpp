// A GLB validator written from the glTF 2.0 specification (§4.4 binary
// glTF layout, §5 properties), for what csmfrac writes: no validator is
// packaged in Debian, and TinyGLTF reads files it was not asked to judge.
// It checks the container (header, chunk types, lengths and alignment) and
// the model's references and ranges (buffers, views, accessors, index
// values, POSITION bounds, unit normals, meshes, nodes, scenes), and names
// the first problem.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "csmfrac/export.hpp"

namespace csmfrac {

namespace {

uint32_t u32(std::string_view b, std::size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);  // GLB is little-endian, as every machine we build on
  return v;
}

std::size_t componentSize(int type) {
  switch (type) {
    case 5120: case 5121: return 1;  // (unsigned) byte
    case 5122: case 5123: return 2;  // (unsigned) short
    case 5125: case 5126: return 4;  // unsigned int, float
    default: return 0;
  }
}

std::size_t componentCount(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

struct Problem {
  std::string what;
};

[[noreturn]] void fail(const std::string& what) { throw Problem{what}; }

// An index into `array` named `key` of `owner`, checked.
std::size_t ref(const nlohmann::json& value, const nlohmann::json& array, const std::string& owner) {
  if (!value.is_number_unsigned() || value.get<std::size_t>() >= array.size())
    fail(owner + " refers to " + value.dump() + ", which does not exist (" + std::to_string(array.size()) + " there)");
  return value.get<std::size_t>();
}

class Model {
 public:
  Model(const nlohmann::json& j, std::string_view bin) : m_j(j), m_bin(bin) {}

  void check() {
    if (!m_j.is_object()) fail("the JSON chunk is not an object");
    if (!m_j.contains("asset") || m_j["asset"].value("version", "") != "2.0") fail("asset.version is not \"2.0\"");
    checkBuffers();
    for (std::size_t i = 0; i < list("bufferViews").size(); ++i) checkView(i);
    for (std::size_t i = 0; i < list("accessors").size(); ++i) checkAccessor(i);
    for (std::size_t i = 0; i < list("meshes").size(); ++i) checkMesh(i);
    const nlohmann::json& nodes = list("nodes");
    // §5.25: the nodes make disjoint trees: each node the child of one
    // parent at most, and no node its own ancestor.
    std::vector<std::size_t> parent(nodes.size(), SIZE_MAX);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const std::string name = "node " + std::to_string(i);
      if (nodes[i].contains("mesh")) ref(nodes[i]["mesh"], list("meshes"), name);
      for (const nlohmann::json& c : nodes[i].value("children", nlohmann::json::array())) {
        const std::size_t child = ref(c, nodes, name);
        if (child == i) fail(name + " is its own child");
        if (parent[child] != SIZE_MAX) fail("node " + std::to_string(child) + " has two parents");
        parent[child] = i;
      }
    }
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      std::size_t up = parent[i];
      for (std::size_t steps = 0; up != SIZE_MAX; up = parent[up])
        if (up == i || ++steps > nodes.size()) fail("node " + std::to_string(i) + " is its own ancestor");
    }
    const nlohmann::json& scenes = list("scenes");
    for (std::size_t i = 0; i < scenes.size(); ++i)
      for (const nlohmann::json& n : scenes[i].value("nodes", nlohmann::json::array()))
        if (parent[ref(n, nodes, "scene " + std::to_string(i))] != SIZE_MAX)
          fail("scene " + std::to_string(i) + " lists node " + n.dump() + ", which is another node's child");
    if (m_j.contains("scene")) ref(m_j["scene"], scenes, "the default scene");
  }

 private:
  const nlohmann::json& list(const char* key) {
    static const nlohmann::json empty = nlohmann::json::array();
    if (!m_j.contains(key)) return empty;
    const nlohmann::json& array = m_j[key];
    if (!array.is_array()) fail(std::string(key) + " is not an array");
    for (std::size_t i = 0; i < array.size(); ++i)
      if (!array[i].is_object()) fail(std::string(key) + "[" + std::to_string(i) + "] is not an object");
    return array;
  }

  std::size_t number(const nlohmann::json& o, const char* key, const std::string& owner, std::size_t fallback,
                     bool required = false) {
    if (!o.contains(key)) {
      if (required) fail(owner + " has no " + key);
      return fallback;
    }
    if (!o[key].is_number_unsigned()) fail(owner + "." + key + " is not a non-negative integer");
    return o[key].get<std::size_t>();
  }

  void checkBuffers() {
    const nlohmann::json& buffers = list("buffers");
    for (std::size_t i = 0; i < buffers.size(); ++i) {
      const std::string name = "buffer " + std::to_string(i);
      const std::size_t length = number(buffers[i], "byteLength", name, 0, true);
      if (length == 0) fail(name + " has byteLength 0 (§5.10: at least 1)");
      if (buffers[i].contains("uri"))
        fail(name + " refers to a file (" + buffers[i]["uri"].dump() + "), not the BIN chunk");
      if (i != 0) fail(name + " has no data: only buffer 0 can be the BIN chunk");
      // §4.4.3.3: the chunk may be padded by up to 3 bytes past the buffer.
      if (length > m_bin.size() || m_bin.size() - length > 3)
        fail(name + " is " + std::to_string(length) + " bytes, the BIN chunk " + std::to_string(m_bin.size()));
    }
  }

  void checkView(std::size_t i) {
    const nlohmann::json& v = list("bufferViews")[i];
    const std::string name = "bufferView " + std::to_string(i);
    const std::size_t buffer = ref(v.value("buffer", nlohmann::json()), list("buffers"), name);
    const std::size_t offset = number(v, "byteOffset", name, 0), length = number(v, "byteLength", name, 0, true);
    const std::size_t size = list("buffers")[buffer]["byteLength"].get<std::size_t>();
    if (length == 0 || offset > size || length > size - offset)
      fail(name + " (bytes " + std::to_string(offset) + " + " + std::to_string(length) + ") is outside its buffer of " +
           std::to_string(size));
    if (v.contains("byteStride")) {
      const std::size_t stride = number(v, "byteStride", name, 0);
      if (stride < 4 || stride > 252 || stride % 4)
        fail(name + ".byteStride " + std::to_string(stride) + " is not 4..252, a multiple of 4");
    }
  }

  void checkAccessor(std::size_t i) {
    const nlohmann::json& a = list("accessors")[i];
    const std::string name = "accessor " + std::to_string(i);
    const int ctype = a.value("componentType", 0);
    const std::size_t csize = componentSize(ctype), ccount = componentCount(a.value("type", ""));
    if (!csize) fail(name + ".componentType " + std::to_string(ctype) + " is not a glTF component type");
    if (!ccount) fail(name + ".type " + a.value("type", nlohmann::json()).dump() + " is not a glTF accessor type");
    const std::size_t count = number(a, "count", name, 0, true);
    if (count == 0) fail(name + ".count is 0");
    if (!a.contains("bufferView")) fail(name + " has no bufferView (sparse and zero-filled accessors are not written)");
    const nlohmann::json& view = list("bufferViews")[ref(a["bufferView"], list("bufferViews"), name)];
    const std::size_t element = csize * ccount, stride = view.value("byteStride", element);
    const std::size_t offset = number(a, "byteOffset", name, 0), viewLength = view["byteLength"].get<std::size_t>();
    if (offset % csize || (offset + view.value("byteOffset", std::size_t(0))) % csize)
      fail(name + " is not aligned to its component size");
    if (stride < element)
      fail(name + " elements of " + std::to_string(element) + " bytes overlap (byteStride " + std::to_string(stride) + ")");
    // Without multiplying: a hostile count must not wrap around.
    if (offset > viewLength || viewLength - offset < element || count - 1 > (viewLength - offset - element) / stride)
      fail(name + " (" + std::to_string(count) + " elements of " + std::to_string(element) + " bytes from " +
           std::to_string(offset) + ") overruns its bufferView of " + std::to_string(viewLength) + " bytes");
    for (const char* key : {"min", "max"})
      if (a.contains(key) && (!a[key].is_array() || a[key].size() != ccount))
        fail(name + "." + key + " does not have " + std::to_string(ccount) + " values");
  }

  // The bytes of element `k` of accessor `i` (checked by checkAccessor).
  const char* element(std::size_t i, std::size_t k) {
    const nlohmann::json& a = list("accessors")[i];
    const nlohmann::json& view = list("bufferViews")[a["bufferView"].get<std::size_t>()];
    const std::size_t size =
        componentSize(a["componentType"].get<int>()) * componentCount(a["type"].get<std::string>());
    const std::size_t at = view.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0)) +
                           k * view.value("byteStride", size);
    return m_bin.data() + at;
  }

  void requireFloatVec3(std::size_t i, const std::string& what) {
    const nlohmann::json& a = list("accessors")[i];
    if (a["componentType"] != 5126 || a["type"] != "VEC3")
      fail(what + " (accessor " + std::to_string(i) + ") is not float VEC3");
  }

  void checkPositions(std::size_t i, const std::string& what) {
    requireFloatVec3(i, what);
    const nlohmann::json& a = list("accessors")[i];
    if (!a.contains("min") || !a.contains("max"))
      fail(what + " (accessor " + std::to_string(i) + ") has no min and max (§5.1.1: required for POSITION)");
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t k = 0; k < a["count"].get<std::size_t>(); ++k) {
      float x[3];
      std::memcpy(x, element(i, k), sizeof x);
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(x[c])) fail(what + " vertex " + std::to_string(k) + " is not finite");
        lo[c] = std::min(lo[c], double(x[c]));
        hi[c] = std::max(hi[c], double(x[c]));
      }
    }
    for (int c = 0; c < 3; ++c)
      if (float(a["min"][std::size_t(c)].get<double>()) != float(lo[c]) ||
          float(a["max"][std::size_t(c)].get<double>()) != float(hi[c]))
        fail(what + " (accessor " + std::to_string(i) + ") min/max are not its data's bounds");
  }

  void checkNormals(std::size_t i, const std::string& what) {
    requireFloatVec3(i, what);
    for (std::size_t k = 0; k < list("accessors")[i]["count"].get<std::size_t>(); ++k) {
      float n[3];
      std::memcpy(n, element(i, k), sizeof n);
      const double length = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
      // §3.7.2.1: unit length; a degenerate face's zero normal is allowed by no one.
      if (!(std::abs(length - 1.0) < 5e-4))
        fail(what + " normal " + std::to_string(k) + " has length " + std::to_string(length));
    }
  }

  // §3.6.2.4: a vertex attribute starts, and strides, on 4-byte boundaries
  // (without a byteStride its elements are packed, so their size is the stride).
  void checkVertexAlignment(std::size_t i, const std::string& what) {
    const nlohmann::json& a = list("accessors")[i];
    const nlohmann::json& view = list("bufferViews")[a["bufferView"].get<std::size_t>()];
    const std::size_t element = componentSize(a["componentType"].get<int>()) * componentCount(a["type"].get<std::string>());
    if ((view.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0))) % 4 ||
        view.value("byteStride", element) % 4)
      fail(what + " (accessor " + std::to_string(i) + ") is not aligned to 4 bytes, as a vertex attribute must be");
  }

  // §3.7.2.1: TEXCOORD_n is float VEC2 (or normalized unsigned byte/short);
  // ours are float, and must be finite.
  void checkTexcoords(std::size_t i, const std::string& what) {
    const nlohmann::json& a = list("accessors")[i];
    const int ctype = a["componentType"].get<int>();
    const bool normalized = (ctype == 5121 || ctype == 5123) && a.value("normalized", false);
    if (a["type"] != "VEC2" || (ctype != 5126 && !normalized))
      fail(what + " (accessor " + std::to_string(i) + ") is not float or normalized unsigned VEC2");
    if (ctype != 5126) return;
    for (std::size_t k = 0; k < a["count"].get<std::size_t>(); ++k) {
      float uv[2];
      std::memcpy(uv, element(i, k), sizeof uv);
      if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
        fail(what + " texture coordinate " + std::to_string(k) + " is not finite");
    }
  }

  void checkMesh(std::size_t m) {
    const nlohmann::json& mesh = list("meshes")[m];
    const std::string name = "mesh " + std::to_string(m);
    if (!mesh.contains("primitives") || !mesh["primitives"].is_array() || mesh["primitives"].empty())
      fail(name + " has no primitives");
    for (std::size_t p = 0; p < mesh["primitives"].size(); ++p) {
      const nlohmann::json& prim = mesh["primitives"][p];
      const std::string pname = name + " primitive " + std::to_string(p);
      if (!prim.contains("attributes") || !prim["attributes"].contains("POSITION")) fail(pname + " has no POSITION");
      std::size_t vertices = 0;
      for (const auto& [key, value] : prim["attributes"].items()) {
        const std::size_t a = ref(value, list("accessors"), pname + " " + key);
        const std::size_t count = list("accessors")[a]["count"].get<std::size_t>();
        if (vertices && count != vertices)
          fail(pname + " attribute " + key + " has " + std::to_string(count) + " elements, POSITION " + std::to_string(vertices));
        vertices = count;
        checkVertexAlignment(a, pname + " " + key);
        if (key == "POSITION") checkPositions(a, pname + " POSITION");
        if (key == "NORMAL") checkNormals(a, pname + " NORMAL");
        if (key.rfind("TEXCOORD_", 0) == 0) checkTexcoords(a, pname + " " + key);
      }
      const int mode = prim.value("mode", 4);
      if (prim.contains("material")) ref(prim["material"], list("materials"), pname);
      if (!prim.contains("indices")) continue;
      const std::size_t ia = ref(prim["indices"], list("accessors"), pname + " indices");
      const nlohmann::json& acc = list("accessors")[ia];
      // §5.11: the view of an index accessor has no stride.
      if (list("bufferViews")[acc["bufferView"].get<std::size_t>()].contains("byteStride"))
        fail(pname + " indices (accessor " + std::to_string(ia) + ") are in a bufferView with a byteStride");
      const int ctype = acc["componentType"].get<int>();
      if (acc["type"] != "SCALAR" || (ctype != 5121 && ctype != 5123 && ctype != 5125))
        fail(pname + " indices (accessor " + std::to_string(ia) + ") are not unsigned SCALAR");
      const std::size_t count = acc["count"].get<std::size_t>();
      if (mode == 4 && count % 3)
        fail(pname + " has " + std::to_string(count) + " triangle indices, not a multiple of 3");
      for (std::size_t k = 0; k < count; ++k) {
        uint32_t v = 0;
        std::memcpy(&v, element(ia, k), componentSize(ctype));
        if (v >= vertices)
          fail(pname + " index " + std::to_string(k) + " is " + std::to_string(v) + ", past its " + std::to_string(vertices) + " vertices");
      }
    }
  }

  const nlohmann::json& m_j;
  std::string_view m_bin;
};

}  // namespace

std::string glbProblem(std::string_view b) {
  try {
    if (b.size() < 20) fail("only " + std::to_string(b.size()) + " bytes, less than a header and a chunk header");
    if (u32(b, 0) != 0x46546C67u) fail("the magic is not \"glTF\"");
    if (u32(b, 4) != 2) fail("the version is " + std::to_string(u32(b, 4)) + ", not 2");
    if (u32(b, 8) != b.size())
      fail("the header says " + std::to_string(u32(b, 8)) + " bytes, the file has " + std::to_string(b.size()));
    const std::size_t jsonLength = u32(b, 12);
    if (u32(b, 16) != 0x4E4F534Au) fail("the first chunk is not JSON");
    if (jsonLength % 4) fail("the JSON chunk's length " + std::to_string(jsonLength) + " is not a multiple of 4");
    if (jsonLength > b.size() - 20) fail("the JSON chunk (" + std::to_string(jsonLength) + " bytes) runs past the end");
    std::string_view bin;
    std::size_t at = 20 + jsonLength;
    if (at < b.size()) {
      if (b.size() - at < 8) fail("a chunk header is cut off at byte " + std::to_string(at));
      const std::size_t binLength = u32(b, at);
      if (u32(b, at + 4) != 0x004E4942u) fail("the second chunk is not BIN");
      if (binLength % 4) fail("the BIN chunk's length " + std::to_string(binLength) + " is not a multiple of 4");
      if (binLength > b.size() - at - 8)
        fail("the BIN chunk says " + std::to_string(binLength) + " bytes, " + std::to_string(b.size() - at - 8) +
             " follow");
      bin = b.substr(at + 8, binLength);
      // §4.4.3.1: chunks of unknown types may follow; they are skipped, but must fit.
      for (at += 8 + binLength; at < b.size();) {
        if (b.size() - at < 8 || u32(b, at) % 4 || u32(b, at) > b.size() - at - 8)
          fail("the chunk at byte " + std::to_string(at) + " does not fit the file");
        at += 8 + std::size_t(u32(b, at));
      }
    }
    nlohmann::json j = nlohmann::json::parse(b.substr(20, jsonLength), nullptr, false);
    if (j.is_discarded()) fail("the JSON chunk is not JSON");
    Model(j, bin).check();
    return {};
  } catch (const Problem& p) {
    return p.what;
  } catch (const nlohmann::json::exception& e) {
    return std::string("a property has the wrong type (") + e.what() + ")";
  }
}

}  // namespace csmfrac
