// PLY surfaces: ascii, binary_little_endian and binary_big_endian. The header
// is parsed into plain element/property descriptions first and every
// property's role (x, y, z, face corners, UVs, or skipped) is decided before any
// data is read, so a header lacking what TetGen needs fails at its own line.
// One value reader then hides the three encodings, so the element walk that
// builds points and fan-triangulated faces is written only once. Any other
// elements and properties (normals, colours, edges) are read and discarded.
#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/surface_readers.hpp"
#include "io/text_lines.hpp"

namespace csmfrac::io {
namespace {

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

// Fewest bytes one entry of `element` can take: binary, each value at its
// type's size and each list empty; ascii, one token per property (the values
// or list length), and each token needs a character plus a separator.
std::size_t minimumEntryBytes(const PlyElement& element, PlyFormat format) {
  std::size_t bytes = 0;
  for (const PlyProperty& property : element.properties) {
    bytes += format == PlyFormat::Ascii ? 2 : plyTypeSize(property.isList ? property.countType : property.type);
  }
  return bytes;
}

// Checked after the header's own rules, before any element is read or any
// memory reserved for it: a count the rest of the file cannot hold means a
// truncated file (or a corrupt header), and an entry without properties
// takes no bytes at all, so its count would bound nothing.
void checkCountsFitBody(const std::string& path, const PlyHeader& header, std::size_t bodyBytes) {
  // Ascii: the last token needs no separator after it.
  std::size_t room = header.format == PlyFormat::Ascii ? bodyBytes + 1 : bodyBytes;
  for (const PlyElement& element : header.elements) {
    if (element.count == 0) continue;
    if (element.properties.empty()) {
      failAt(path, element.headerLine,
             "element '" + element.name + "' declares " + std::to_string(element.count) +
                 " entries but has no properties");
    }
    const std::size_t entryBytes = minimumEntryBytes(element, header.format);
    const std::size_t fit = room / entryBytes;
    if (element.count > fit) {
      failAt(path, element.headerLine,
             "truncated file: element '" + element.name + "' declares " + std::to_string(element.count) +
                 " entries, but the " + std::to_string(bodyBytes) + " bytes after the header have room for at most " +
                 std::to_string(fit));
    }
    room -= element.count * entryBytes;
  }
}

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
      double version = 0.0;
      if (!parseReal(words[2], version) || version != 1.0)
        failAt(path, line, "unsupported PLY version '" + std::string(words[2]) + "' (only 1.0 exists)");
      haveFormat = true;
    } else if (words[0] == "element") {
      int64_t count = 0;
      if (words.size() != 3 || !parseInteger(words[2], count) || count < 0 || count > int64_t{UINT32_MAX}) {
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
  TextLines m_text;
  std::size_t m_token = 0;
  const std::string* m_element = nullptr;
  std::size_t m_index = 0;
};

// Which property feeds x, y, z (0..2), the face corners (kCorners) or a
// vertex's texture coordinate (kU, kV: s/t, u/v or texture_u/texture_v, as
// Blender and others write them) in each element; kSkip marks one to skip.
// Decided for every element before any data is read, so a header without x
// or vertex_indices fails at its line.
constexpr int kSkip = -1;
constexpr int kCorners = 3;
constexpr int kU = 4, kV = 5;

std::vector<std::vector<int>> propertyRoles(const std::string& path, const PlyHeader& header,
                                            const PlyElement* vertexElement) {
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
      } else if (isVertex && !property.isList && (property.name == "s" || property.name == "u" ||
                                                  property.name == "texture_u")) {
        role[p] = kU;
      } else if (isVertex && !property.isList && (property.name == "t" || property.name == "v" ||
                                                  property.name == "texture_v")) {
        role[p] = kV;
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
  return roles;
}

// A vertex index as read, for messages. Not through int64_t: an ascii body
// can hold any number (1e300), and casting one beyond int64_t is undefined.
std::string indexText(double index) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, index).ptr);
}

// One list property of an element: a face's corners (fanned into
// triangles) or a list nobody reads (its values skipped).
void readListProperty(PlyValues& values, const PlyProperty& property, int role, std::size_t vertexCount,
                      std::vector<uint32_t>& polygon, std::vector<Tri>& triangles) {
  const double length = values.read(property.countType);
  if (!(length >= 0 && length <= double(UINT32_MAX)) || length != std::floor(length)) {
    values.fail("bad list length");
  }
  if (role == kCorners && length < 3) {
    values.fail("face with " + std::to_string(static_cast<int64_t>(length)) + " vertices, at least 3 needed");
  }
  polygon.clear();
  for (std::size_t k = 0; k < static_cast<std::size_t>(length); ++k) {
    const double item = values.read(property.type);
    if (role != kCorners) continue;
    if (item != std::floor(item)) values.fail("malformed vertex index");
    if (item < 0 || item >= static_cast<double>(vertexCount)) {
      values.fail("vertex index " + indexText(item) + " out of range (" +
                  std::to_string(vertexCount) + " vertices)");
    }
    polygon.push_back(static_cast<uint32_t>(item));
  }
  if (role == kCorners) addFan(polygon, triangles);
}

}  // namespace

TriangleSurface readPly(const std::string& path) {
  const std::string bytes = readFileBytes(path);
  const PlyHeader header = readPlyHeader(path, bytes);

  const PlyElement* vertexElement = nullptr;
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") vertexElement = &element;
  }
  if (!vertexElement) failAt(path, header.lineCount, "no 'vertex' element in the header");
  const std::size_t vertexCount = vertexElement->count;
  const std::vector<std::vector<int>> roles = propertyRoles(path, header, vertexElement);

  checkCountsFitBody(path, header, bytes.size() - header.bodyOffset);

  TriangleSurface surface;
  surface.source = path;
  surface.points.reserve(vertexCount);  // now bounded by the file size
  PlyValues values(path, bytes, header);
  std::vector<uint32_t> polygon;
  const std::vector<int>& vertexRoles = roles[std::size_t(vertexElement - header.elements.data())];
  const bool haveUv = std::count(vertexRoles.begin(), vertexRoles.end(), kU) == 1 &&
                      std::count(vertexRoles.begin(), vertexRoles.end(), kV) == 1;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const PlyElement& element = header.elements[e];
    const std::vector<int>& role = roles[e];
    const bool isVertex = &element == vertexElement;
    for (std::size_t i = 0; i < element.count; ++i) {
      values.setContext(element.name, i);
      Vec3d point{};
      TexCoord uv{};
      for (std::size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (property.isList) {
          readListProperty(values, property, role[p], vertexCount, polygon, surface.triangles);
          continue;
        }
        const double value = values.read(property.type);
        if (role[p] == kSkip || (role[p] >= kU && !haveUv)) continue;
        if (!std::isfinite(value)) values.fail("non-finite " + property.name + " coordinate");
        if (role[p] < kCorners) {
          point[role[p]] = value;
        } else {
          if (std::fabs(value) > std::numeric_limits<float>::max())
            values.fail(property.name + " texture coordinate out of range (at most 3.4e38 in size, a float's limit)");
          uv[std::size_t(role[p] - kU)] = float(value);
        }
      }
      if (isVertex) surface.points.push_back(point);
      if (isVertex && haveUv) surface.texcoords.push_back(uv);
    }
  }
  values.expectEnd();
  // Per-vertex UVs: each corner takes its vertex's.
  if (haveUv) surface.triangleTexcoords = surface.triangles;
  return surface;
}

}  // namespace csmfrac::io
