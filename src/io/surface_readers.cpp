// Triangle surface readers: OBJ, STL (ascii and binary) and PLY (ascii and
// both binary byte orders). They produce the closed input surface that
// tetrahedralize() hands to TetGen, so they keep only what TetGen needs:
// positions and triangles (polygons fan-triangulated). Everything else in
// these formats (normals, texture coordinates, colours, groups) is skipped.
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "io/text_lines.hpp"

namespace csmfrac {
namespace {

[[noreturn]] void failAt(const std::string& path, std::size_t line, const std::string& message) {
  throw Error(ErrorKind::Parse, locate(path, line, message));
}

// Polygons of any size become a fan around their first corner; the formats
// here store convex faces in practice, and TetGen re-triangulates anyway.
void addFan(const std::vector<uint32_t>& polygon, std::vector<Tri>& triangles) {
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
}

// ---------------------------------------------------------------- OBJ

TriangleSurface readObj(const std::string& path) {
  io::TextLines in(io::readFileBytes(path), path, '#');
  TriangleSurface surface;
  surface.source = path;
  // Faces may name vertices defined further down, so positive indices are
  // checked once the whole file is read; this remembers where each came from.
  std::vector<std::size_t> triangleLine;
  std::vector<uint32_t> polygon;
  bool any = false;
  while (in.next()) {
    any = true;
    const std::string_view keyword = in.token(0);
    if (keyword == "v") {
      if (in.size() < 4 || in.size() > 5) {
        in.fail("vertex line has " + std::to_string(in.size() - 1) + " values, expected \"v x y z [w]\"");
      }
      surface.points.push_back({in.finiteReal(1, "x coordinate"), in.finiteReal(2, "y coordinate"),
                                in.finiteReal(3, "z coordinate")});
    } else if (keyword == "f") {
      if (in.size() < 4) in.fail("face with " + std::to_string(in.size() - 1) + " vertices, at least 3 needed");
      polygon.clear();
      for (std::size_t k = 1; k < in.size(); ++k) {
        // "v", "v/vt", "v//vn" and "v/vt/vn" all start with the position index.
        const std::string_view corner = in.token(k);
        const std::string_view index = corner.substr(0, corner.find('/'));
        int64_t v = 0;
        if (!io::parseInteger(index, v)) in.fail("malformed face vertex '" + std::string(corner) + "'");
        if (v == 0) in.fail("vertex index 0 out of range (OBJ indices start at 1)");
        // Negative indices count back from the most recent vertex.
        const int64_t resolved = v > 0 ? v - 1 : static_cast<int64_t>(surface.points.size()) + v;
        if (resolved < 0 || resolved > int64_t{UINT32_MAX}) {
          in.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(surface.points.size()) +
                  " vertices so far)");
        }
        polygon.push_back(static_cast<uint32_t>(resolved));
      }
      addFan(polygon, surface.triangles);
      triangleLine.resize(surface.triangles.size(), in.line());
    }
  }
  if (!any) in.fail("empty file, expected 'v' and 'f' lines");
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    for (uint32_t v : surface.triangles[t]) {
      if (v >= surface.points.size()) {
        failAt(path, triangleLine[t], "vertex index " + std::to_string(v + 1) + " out of range (the file has " +
                                          std::to_string(surface.points.size()) + " vertices)");
      }
    }
  }
  return surface;
}

// ---------------------------------------------------------------- STL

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
  io::TextLines in(std::move(bytes), path, '\0');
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
    const std::string keyword = io::toLower(in.token(0));
    if (keyword == "solid") {
      expect(state == State::OutsideSolid, "'facet' or 'endsolid'");
      state = State::InSolid;
    } else if (keyword == "endsolid") {
      expect(state == State::InSolid, "'endfacet' or 'endloop' first");
      state = State::OutsideSolid;
    } else if (keyword == "facet") {
      expect(state == State::InSolid, "'solid' before 'facet'");
      state = State::InFacet;
    } else if (keyword == "outer") {
      expect(state == State::InFacet, "'facet' before 'outer loop'");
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

TriangleSurface readStl(const std::string& path) {
  std::string bytes = io::readFileBytes(path);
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
  if (start != std::string::npos && io::toLower(bytes.substr(start, 5)) == "solid" &&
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

// ---------------------------------------------------------------- PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parsePlyType(std::string_view name, PlyType& type) {
  static const std::array<std::pair<std::string_view, PlyType>, 16> kNames = {{
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},     {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},   {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16}, {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},   {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64},
  }};
  for (const auto& [n, t] : kNames) {
    if (n == name) {
      type = t;
      return true;
    }
  }
  return false;
}

std::size_t plyTypeSize(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

bool isIntegerType(PlyType type) { return type != PlyType::Float32 && type != PlyType::Float64; }

struct PlyProperty {
  std::string name;
  bool isList = false;
  PlyType type = PlyType::Float32;       // value type (item type for lists)
  PlyType countType = PlyType::UInt8;    // lists only
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::size_t headerLine = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t bodyOffset = 0;
  std::size_t lineCount = 0;  // lines up to and including end_header
};

PlyHeader readPlyHeader(const std::string& path, const std::string& bytes) {
  PlyHeader header;
  bool haveFormat = false;
  std::size_t cursor = 0;
  std::size_t line = 0;
  while (true) {
    if (cursor >= bytes.size()) {
      failAt(path, line == 0 ? 1 : line, line == 0 ? "empty file" : "truncated header: no end_header");
    }
    std::size_t end = bytes.find('\n', cursor);
    if (end == std::string::npos) end = bytes.size();
    std::string_view text(bytes.data() + cursor, end - cursor);
    cursor = end + 1;
    ++line;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);

    // Split on spaces; header lines are short and plain.
    std::vector<std::string_view> words;
    for (std::size_t i = 0; i < text.size();) {
      const std::size_t j = std::min(text.find_first_of(" \t", i), text.size());
      if (j > i) words.push_back(text.substr(i, j - i));
      i = j + 1;
    }
    if (line == 1) {
      if (words.size() != 1 || words[0] != "ply") failAt(path, 1, "not a PLY file: expected 'ply' on the first line");
      continue;
    }
    if (words.empty() || words[0] == "comment" || words[0] == "obj_info") continue;
    if (words[0] == "format") {
      if (words.size() != 3) failAt(path, line, "bad format line, expected \"format <type> 1.0\"");
      if (words[1] == "ascii") header.format = PlyFormat::Ascii;
      else if (words[1] == "binary_little_endian") header.format = PlyFormat::BinaryLittle;
      else if (words[1] == "binary_big_endian") header.format = PlyFormat::BinaryBig;
      else failAt(path, line, "unknown PLY format '" + std::string(words[1]) + "'");
      haveFormat = true;
    } else if (words[0] == "element") {
      int64_t count = 0;
      if (words.size() != 3 || !io::parseInteger(words[2], count) || count < 0 || count > int64_t{UINT32_MAX}) {
        failAt(path, line, "bad element line, expected \"element <name> <count>\"");
      }
      header.elements.push_back({std::string(words[1]), static_cast<std::size_t>(count), line, {}});
    } else if (words[0] == "property") {
      if (header.elements.empty()) failAt(path, line, "property before any element");
      PlyProperty property;
      if (words.size() == 5 && words[1] == "list") {
        property.isList = true;
        if (!parsePlyType(words[2], property.countType) || !parsePlyType(words[3], property.type)) {
          failAt(path, line, "unknown property type in '" + std::string(text) + "'");
        }
        if (!isIntegerType(property.countType)) failAt(path, line, "list count type must be an integer type");
        property.name = words[4];
      } else if (words.size() == 3) {
        if (!parsePlyType(words[1], property.type)) {
          failAt(path, line, "unknown property type '" + std::string(words[1]) + "'");
        }
        property.name = words[2];
      } else {
        failAt(path, line, "bad property line '" + std::string(text) + "'");
      }
      header.elements.back().properties.push_back(property);
    } else if (words[0] == "end_header") {
      if (!haveFormat) failAt(path, line, "no format line before end_header");
      header.bodyOffset = std::min(cursor, bytes.size());
      header.lineCount = line;
      return header;
    } else {
      failAt(path, line, "unknown header keyword '" + std::string(words[0]) + "'");
    }
  }
}

// Reads the values of the body one at a time, from text tokens or from bytes
// in either order, so that the element walk below is written once.
class PlyValues {
 public:
  PlyValues(const std::string& path, const std::string& bytes, const PlyHeader& header)
      : m_path(path), m_bytes(bytes), m_offset(header.bodyOffset), m_format(header.format),
        m_text(header.format == PlyFormat::Ascii ? bytes.substr(header.bodyOffset) : std::string(), path, '\0',
               header.lineCount + 1) {}

  void setContext(const std::string& element, std::size_t index) {
    m_element = &element;
    m_index = index;
  }

  double read(PlyType type) {
    if (m_format == PlyFormat::Ascii) {
      while (m_token >= m_text.size()) {
        if (!m_text.next()) fail("truncated file: data ends inside this element");
        m_token = 0;
      }
      return m_text.real(m_token++, "property value");
    }
    const std::size_t size = plyTypeSize(type);
    if (m_bytes.size() - m_offset < size) fail("truncated file: data ends inside this element");
    uint64_t raw = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t at = m_format == PlyFormat::BinaryLittle ? m_offset + size - 1 - i : m_offset + i;
      raw = (raw << 8) | static_cast<unsigned char>(m_bytes[at]);
    }
    m_offset += size;
    switch (type) {
      case PlyType::Int8: return static_cast<int8_t>(raw);
      case PlyType::UInt8: return static_cast<uint8_t>(raw);
      case PlyType::Int16: return static_cast<int16_t>(raw);
      case PlyType::UInt16: return static_cast<uint16_t>(raw);
      case PlyType::Int32: return static_cast<int32_t>(raw);
      case PlyType::UInt32: return static_cast<uint32_t>(raw);
      case PlyType::Float32: return std::bit_cast<float>(static_cast<uint32_t>(raw));
      case PlyType::Float64: return std::bit_cast<double>(raw);
    }
    return 0.0;
  }

  void expectEnd() {
    if (m_format == PlyFormat::Ascii) {
      if (m_token < m_text.size() || m_text.next()) m_text.fail("unexpected data after the last element");
    } else if (m_offset != m_bytes.size()) {
      failAt(m_path, 0, std::to_string(m_bytes.size() - m_offset) + " bytes of unexpected data after the last element");
    }
  }

  // Ascii errors name the line; binary ones the element and byte offset.
  [[noreturn]] void fail(const std::string& message) const {
    const std::string where = (m_element ? *m_element : std::string("element")) + " " + std::to_string(m_index);
    if (m_format == PlyFormat::Ascii) m_text.fail(where + ": " + message);
    failAt(m_path, 0, where + " (byte offset " + std::to_string(m_offset) + "): " + message);
  }

 private:
  const std::string& m_path;
  const std::string& m_bytes;
  std::size_t m_offset;
  PlyFormat m_format;
  io::TextLines m_text;
  std::size_t m_token = 0;
  const std::string* m_element = nullptr;
  std::size_t m_index = 0;
};

TriangleSurface readPly(const std::string& path) {
  const std::string bytes = io::readFileBytes(path);
  const PlyHeader header = readPlyHeader(path, bytes);

  const PlyElement* vertexElement = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") vertexElement = &element;
  }
  if (!vertexElement) failAt(path, header.lineCount, "no 'vertex' element in the header");
  const std::size_t vertexCount = vertexElement->count;

  // Which property feeds x, y, z (0..2) or the face corners (3) in each
  // element; -1 marks one to skip. Decided for every element before any
  // data is read, so a header without x or vertex_indices fails at its line.
  constexpr int kSkip = -1;
  constexpr int kCorners = 3;
  std::vector<std::vector<int>> roles;
  for (const PlyElement& element : header.elements) {
    std::vector<int>& role = roles.emplace_back(element.properties.size(), kSkip);
    const bool isVertex = &element == vertexElement;
    const bool isFace = element.name == "face";
    std::array<bool, 3> haveAxis{};
    bool haveCorners = false;
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const PlyProperty& property = element.properties[p];
      if (isVertex && !property.isList && property.name.size() == 1 && property.name[0] >= 'x' &&
          property.name[0] <= 'z') {
        role[p] = property.name[0] - 'x';
        haveAxis[static_cast<std::size_t>(role[p])] = true;
      } else if (isFace && property.isList && !haveCorners &&
                 (property.name == "vertex_indices" || property.name == "vertex_index")) {
        if (!isIntegerType(property.type)) failAt(path, element.headerLine, "face vertex indices must be integers");
        role[p] = kCorners;
        haveCorners = true;
      }
    }
    if (isVertex && !(haveAxis[0] && haveAxis[1] && haveAxis[2])) {
      failAt(path, element.headerLine, "vertex element lacks an x, y or z property");
    }
    if (isFace && !haveCorners) {
      failAt(path, element.headerLine, "face element lacks a 'vertex_indices' list property");
    }
  }

  TriangleSurface surface;
  surface.source = path;
  surface.points.reserve(vertexCount);
  PlyValues values(path, bytes, header);
  std::vector<uint32_t> polygon;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    const std::vector<int>& role = roles[e];
    const bool isVertex = &element == vertexElement;
    for (std::size_t i = 0; i < element.count; ++i) {
      values.setContext(element.name, i);
      Vec3d point{};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.isList) {
          const double value = values.read(property.type);
          if (role[p] != kSkip) {
            if (!std::isfinite(value)) values.fail("non-finite " + property.name + " coordinate");
            point[role[p]] = value;
          }
          continue;
        }
        const double length = values.read(property.countType);
        if (!(length >= 0 && length <= double(UINT32_MAX)) || length != std::floor(length)) {
          values.fail("bad list length");
        }
        if (role[p] == kCorners && length < 3) {
          values.fail("face with " + std::to_string(static_cast<int64_t>(length)) + " vertices, at least 3 needed");
        }
        polygon.clear();
        for (std::size_t k = 0; k < static_cast<std::size_t>(length); ++k) {
          const double item = values.read(property.type);
          if (role[p] != kCorners) continue;
          if (item != std::floor(item)) values.fail("malformed vertex index");
          if (item < 0 || item >= static_cast<double>(vertexCount)) {
            values.fail("vertex index " + std::to_string(static_cast<int64_t>(item)) + " out of range (" +
                        std::to_string(vertexCount) + " vertices)");
          }
          polygon.push_back(static_cast<uint32_t>(item));
        }
        if (role[p] == kCorners) addFan(polygon, surface.triangles);
      }
      if (isVertex) surface.points.push_back(point);
    }
  }
  values.expectEnd();
  return surface;
}

}  // namespace

TriangleSurface readSurface(const std::string& path) {
  const std::string extension = io::fileExtension(path);
  TriangleSurface surface;
  if (extension == ".obj") surface = readObj(path);
  else if (extension == ".stl") surface = readStl(path);
  else if (extension == ".ply") surface = readPly(path);
  else {
    throw Error(ErrorKind::Usage, locate(path, 0, "unknown surface extension '" + extension +
                                                      "' (supported: .obj, .stl, .ply)"));
  }
  if (surface.triangles.empty()) throw Error(ErrorKind::Mesh, locate(path, 0, "no triangles in the file"));
  return surface;
}

}  // namespace csmfrac
