// STL surfaces, ascii and binary. STL keeps no shared vertices (every facet
// lists its own three corners), so corners are merged by exact bit pattern to
// give TetGen a connected, closed surface, and facets that collapse in the
// merge are dropped. The two encodings are told apart by the binary file's
// exactly determined size first, because many binary files also begin with
// "solid"; normals and attribute bytes are ignored.
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac::io {
namespace {

// STL stores every triangle's corners separately; the solid only becomes a
// closed surface TetGen can use once equal corners are shared again.
class VertexMerger {
 public:
  explicit VertexMerger(TriangleSurface& surface) : m_surface(surface) {}

  uint32_t add(const Vec3d& p) {
    // Adding 0.0 turns -0.0 into +0.0 so that the two compare equal here too.
    const Key key{std::bit_cast<uint64_t>(p.x + 0.0), std::bit_cast<uint64_t>(p.y + 0.0),
                  std::bit_cast<uint64_t>(p.z + 0.0)};
    const auto [it, inserted] = m_index.emplace(key, static_cast<uint32_t>(m_surface.points.size()));
    if (inserted) m_surface.points.push_back(p);
    return it->second;
  }

  // Triangles whose corners merged into fewer than three points carry no
  // area (common in exported STL); they would only make TetGen fail.
  void addTriangle(const std::array<Vec3d, 3>& corners) {
    const Tri tri{add(corners[0]), add(corners[1]), add(corners[2])};
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[2] != tri[0]) m_surface.triangles.push_back(tri);
  }

 private:
  using Key = std::array<uint64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      uint64_t h = k[0] * 0x9e3779b97f4a7c15ULL;
      h ^= k[1] + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h ^= k[2] + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      return static_cast<std::size_t>(h);
    }
  };
  TriangleSurface& m_surface;
  std::unordered_map<Key, uint32_t, KeyHash> m_index;
};

uint32_t loadLittle32(const std::string& bytes, std::size_t offset) {
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(i)]);
  return value;
}

constexpr std::size_t kStlHeaderBytes = 84;   // 80-byte comment + uint32 count
constexpr std::size_t kStlTriangleBytes = 50;  // normal, 3 corners, uint16 attribute

TriangleSurface readStlBinary(const std::string& path, const std::string& bytes) {
  TriangleSurface surface;
  surface.source = path;
  VertexMerger merger(surface);
  const std::size_t count = loadLittle32(bytes, 80);
  for (std::size_t t = 0; t < count; ++t) {
    const std::size_t base = kStlHeaderBytes + t * kStlTriangleBytes + 12;  // skip the normal
    std::array<Vec3d, 3> corners{};
    for (std::size_t c = 0; c < 3; ++c) {
      for (int axis = 0; axis < 3; ++axis) {
        const float value = std::bit_cast<float>(loadLittle32(bytes, base + 12 * c + 4 * static_cast<std::size_t>(axis)));
        if (!std::isfinite(value)) {
          failAt(path, 0, "triangle " + std::to_string(t) + " (byte offset " + std::to_string(base + 12 * c) +
                              "): non-finite vertex coordinate");
        }
        corners[c][axis] = value;
      }
    }
    merger.addTriangle(corners);
  }
  return surface;
}

TriangleSurface readStlAscii(const std::string& path, std::string bytes) {
  TextLines in(std::move(bytes), path, '\0');
  TriangleSurface surface;
  surface.source = path;
  VertexMerger merger(surface);
  enum class State { OutsideSolid, InSolid, InFacet, InLoop, LoopDone };
  State state = State::OutsideSolid;
  std::array<Vec3d, 3> corners{};
  std::size_t cornerCount = 0;
  const auto expect = [&](bool ok, const char* wanted) {
    if (!ok) in.fail("unexpected '" + std::string(in.token(0)) + "', expected " + wanted);
  };
  while (in.next()) {
    const std::string keyword = toLower(in.token(0));
    if (keyword == "solid") {
      expect(state == State::OutsideSolid, "'facet' or 'endsolid'");
      state = State::InSolid;
    } else if (keyword == "endsolid") {
      expect(state == State::InSolid, "'endfacet' or 'endloop' first");
      state = State::OutsideSolid;
    } else if (keyword == "facet") {
      expect(state == State::InSolid, "'solid' before 'facet'");
      // "facet normal nx ny nz": the normal is not used (exporters write
      // NaN in many spellings), but nothing else may follow "facet".
      if (in.size() > 5 || (in.size() > 1 && toLower(in.token(1)) != "normal"))
        in.fail("expected \"facet normal <nx> <ny> <nz>\"");
      state = State::InFacet;
    } else if (keyword == "outer") {
      expect(state == State::InFacet, "'facet' before 'outer loop'");
      if (in.size() > 2 || (in.size() == 2 && toLower(in.token(1)) != "loop")) in.fail("expected \"outer loop\"");
      state = State::InLoop;
      cornerCount = 0;
    } else if (keyword == "vertex") {
      expect(state == State::InLoop, "'outer loop' before 'vertex'");
      if (in.size() != 4) in.fail("vertex line has " + std::to_string(in.size() - 1) + " values, expected 3");
      if (cornerCount == 3) in.fail("more than 3 vertices in a facet");
      corners[cornerCount++] = {in.finiteReal(1, "x coordinate"), in.finiteReal(2, "y coordinate"),
                                in.finiteReal(3, "z coordinate")};
    } else if (keyword == "endloop") {
      expect(state == State::InLoop, "'outer loop' before 'endloop'");
      if (cornerCount != 3) in.fail("facet has " + std::to_string(cornerCount) + " vertices, expected 3");
      merger.addTriangle(corners);
      state = State::LoopDone;
    } else if (keyword == "endfacet") {
      expect(state == State::LoopDone, "'endloop' before 'endfacet'");
      state = State::InSolid;
    } else {
      in.fail("unexpected '" + std::string(in.token(0)) + "' in ascii STL");
    }
  }
  if (state != State::OutsideSolid) in.fail("truncated file: missing 'endsolid'");
  return surface;
}

}  // namespace

TriangleSurface readStl(const std::string& path) {
  std::string bytes = readFileBytes(path);
  if (bytes.empty()) failAt(path, 1, "empty file");
  // Many binary STL files start their 80-byte comment with "solid" too, so
  // the size, which a binary file fixes exactly, decides first.
  if (bytes.size() >= kStlHeaderBytes) {
    const uint64_t count = loadLittle32(bytes, 80);
    if (kStlHeaderBytes + count * kStlTriangleBytes == bytes.size()) return readStlBinary(path, bytes);
  }
  // An ascii file never holds a NUL byte, while a binary one nearly always
  // does (zero coordinates, the high bytes of its count); checking for one
  // keeps a truncated binary file with a "solid" header out of the ascii parser.
  const std::size_t start = bytes.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && toLower(bytes.substr(start, 5)) == "solid" &&
      bytes.find('\0') == std::string::npos) {
    return readStlAscii(path, std::move(bytes));
  }
  if (bytes.size() < kStlHeaderBytes) {
    failAt(path, 0, "not an STL file: no ascii 'solid' and shorter than the 84-byte binary header");
  }
  const uint64_t count = loadLittle32(bytes, 80);
  failAt(path, 0, "binary STL size mismatch: header declares " + std::to_string(count) + " triangles (" +
                      std::to_string(kStlHeaderBytes + count * kStlTriangleBytes) + " bytes), file has " +
                      std::to_string(bytes.size()) + " bytes");
}

}  // namespace csmfrac::io
