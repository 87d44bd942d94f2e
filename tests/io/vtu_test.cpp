// VTU frames: the binary form (appended, zlib in VTK's block layout) holds
// exactly the arrays of the ASCII form, decoded here from the bytes as a
// VTK reader would, and is much smaller.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <map>
#include <utility>
#include <vector>
#include <sstream>
#include <string>

#include "csmfrac/export.hpp"
#include "test_meshes.hpp"

namespace csmfrac {
namespace {

// name -> the array's bytes, from an ASCII file (by its type) or a binary one.
using Arrays = std::map<std::string, std::string>;

// The value of attribute `key` in a tag's text, or "".
std::string attribute(const std::string& tag, const std::string& key) {
  const std::size_t at = tag.find(" " + key + "=\"");
  if (at == std::string::npos) return "";
  const std::size_t from = at + key.size() + 3;
  return tag.substr(from, tag.find('"', from) - from);
}

// Each <DataArray ...> tag (plain string search: std::regex recurses per
// character and would overflow the stack on a frame's worth of text).
std::vector<std::pair<std::string, std::size_t>> dataArrayTags(const std::string& text, std::size_t end) {
  std::vector<std::pair<std::string, std::size_t>> tags;  // tag, offset just past it
  for (std::size_t at = text.find("<DataArray "); at < end; at = text.find("<DataArray ", at + 1)) {
    const std::size_t close = text.find('>', at);
    tags.emplace_back(text.substr(at, close - at + 1), close + 1);
  }
  return tags;
}

std::string nameOf(const std::string& tag) {
  const std::string name = attribute(tag, "Name");
  return name.empty() ? "points" : name;
}

Arrays asciiArrays(const std::string& text) {
  Arrays out;
  for (const auto& [tag, from] : dataArrayTags(text, text.size())) {
    const std::string type = attribute(tag, "type");
    std::istringstream values(text.substr(from, text.find("</DataArray>", from) - from));
    std::string bytes;
    for (std::string v; values >> v;) {
      if (type == "Float32") {
        const float f = std::stof(v);
        bytes.append(reinterpret_cast<const char*>(&f), 4);
      } else if (type == "UInt8") {
        bytes.push_back(char(std::stoi(v)));
      } else {
        const uint32_t u = uint32_t(std::stoll(v));
        bytes.append(reinterpret_cast<const char*>(&u), 4);
      }
    }
    out[nameOf(tag)] = bytes;
  }
  return out;
}

Arrays binaryArrays(const std::string& text) {
  Arrays out;
  const std::string marker = "<AppendedData encoding=\"raw\">\n_";
  const std::size_t start = text.find(marker);
  EXPECT_NE(start, std::string::npos);
  if (start == std::string::npos) return out;
  const char* data = text.data() + start + marker.size();
  for (const auto& [tag, from] : dataArrayTags(text, start)) {
    EXPECT_EQ(attribute(tag, "format"), "appended") << tag;
    const char* p = data + std::stoul(attribute(tag, "offset"));
    uint64_t blocks, blockSize, lastSize;
    std::memcpy(&blocks, p, 8);
    std::memcpy(&blockSize, p + 8, 8);
    std::memcpy(&lastSize, p + 16, 8);
    const char* block = p + 24 + 8 * blocks;
    std::string bytes;
    for (uint64_t b = 0; b < blocks; ++b) {
      uint64_t packed;
      std::memcpy(&packed, p + 24 + 8 * b, 8);
      // VTK's rule: the last block's size, 0 meaning a full block.
      uLongf size = uLongf(b + 1 == blocks && lastSize != 0 ? lastSize : blockSize);
      std::string raw(size, '\0');
      EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &size, reinterpret_cast<const Bytef*>(block), uLong(packed)),
                Z_OK);
      bytes += raw.substr(0, size);
      block += packed;
    }
    out[nameOf(tag)] = bytes;
  }
  return out;
}

// With every tet invalid the cell arrays are empty: a header of no blocks,
// as VTK writes it, and the arrays after it still where their offsets say.
TEST(Vtu, EmptyArraysHaveNoBlocks) {
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 1}, 1, 1, 1);
  for (auto& valid : mesh.tetValid) valid = 0;
  const std::string binary = tetsVtuText(mesh, mesh.restPos, mesh.restPos, {}, VtuEncoding::Binary);
  const Arrays b = binaryArrays(binary);
  EXPECT_EQ(b.at("types").size(), 0u);
  EXPECT_EQ(b.at("points").size(), mesh.vertexCount() * 12);
}

TEST(Vtu, TheBinaryFrameHoldsTheAsciiFramesArraysAndIsSmaller) {
  // Big enough for arrays of several 32 KiB blocks: 9 x 9 x 40 cells.
  TetMesh mesh = test::gridBox({0, 0, 0}, {1, 1, 4}, 9, 9, 40);
  std::vector<Vec3f> velocity(mesh.vertexCount());
  for (std::size_t v = 0; v < velocity.size(); ++v) velocity[v] = {float(v) * 1e-3f, -1.0f, 0.5f};
  std::vector<Vec3f> pos = mesh.restPos;
  for (Vec3f& p : pos) p.y += 0.25f * p.z;
  mesh.tetValid[7] = 0;  // an invalid tet is left out of both
  std::vector<uint32_t> piece(mesh.tetCount(), 3);
  const std::string ascii = tetsVtuText(mesh, pos, velocity, piece, VtuEncoding::Ascii);
  const std::string binary = tetsVtuText(mesh, pos, velocity, piece, VtuEncoding::Binary);
  const Arrays a = asciiArrays(ascii), b = binaryArrays(binary);
  ASSERT_EQ(a.size(), 7u);  // velocity, rest_position, piece, points, connectivity, offsets, types
  ASSERT_EQ(b.size(), 7u);
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_EQ(b.at(name).size(), bytes.size()) << name;
    // Floats in the ASCII file carry 7 digits; compare exactly the others.
    if (name != "velocity" && name != "rest_position" && name != "points") {
      EXPECT_EQ(b.at(name), bytes) << name;
    }
  }
  EXPECT_EQ(b.at("points").size(), mesh.vertexCount() * 12);
  EXPECT_EQ(std::memcmp(b.at("points").data(), pos.data(), pos.size() * 12), 0);  // bit for bit
  EXPECT_EQ(b.at("types").size(), mesh.tetCount() - 1);
  EXPECT_GT(b.at("points").size(), 1u << 15);  // two blocks, the connectivity ten
  EXPECT_NE(binary.find("header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_LT(binary.size() * 3, ascii.size());
}

}  // namespace
}  // namespace csmfrac
