// ParaView output: one VTK XML UnstructuredGrid per frame and a .pvd
// collection that ties them to times. A frame is binary by default: every
// array in the appended section, raw bytes compressed with zlib in VTK's
// block layout (vtkZLibDataCompressor, UInt64 headers), which ParaView and
// VTK's readers take as it is; ASCII (output.format "ascii") is easy to read
// and diff. Both hold the same arrays, in the same order.
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"

namespace csmfrac {

namespace {

// One DataArray: its VTK type and components, and its values as bytes.
struct VtuArray {
  const char* type;  // Float32, UInt32, Int32, UInt8
  const char* name;  // nullptr: no Name attribute (the Points array)
  int components = 1;
  std::vector<unsigned char> bytes;
};

template <typename T>
void put(VtuArray& a, T value) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(&value);
  a.bytes.insert(a.bytes.end(), p, p + sizeof(T));
}

void putVec(VtuArray& a, const Vec3f& v) {
  put(a, v.x);
  put(a, v.y);
  put(a, v.z);
}

// The array's values as text, `components` to a line.
void appendAscii(std::string& out, const VtuArray& a) {
  char buf[32];
  const bool isFloat = std::strcmp(a.type, "Float32") == 0, isByte = std::strcmp(a.type, "UInt8") == 0;
  const std::size_t size = isByte ? 1 : 4, count = a.bytes.size() / size;
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = a.bytes.data() + i * size;
    if (isFloat) {
      float f;
      std::memcpy(&f, p, 4);
      std::snprintf(buf, sizeof buf, "%.7g", f);
    } else if (isByte) {
      std::snprintf(buf, sizeof buf, "%u", unsigned(*p));
    } else {
      uint32_t u;
      std::memcpy(&u, p, 4);
      std::snprintf(buf, sizeof buf, std::strcmp(a.type, "Int32") == 0 ? "%d" : "%u", u);
    }
    out += buf;
    out += (i + 1) % std::size_t(a.components) == 0 ? '\n' : ' ';
  }
}

// VTK's compressed block layout: a header of UInt64 words (block count,
// block size, size of the last block, then each block's compressed size)
// and the zlib streams of the blocks.
constexpr std::size_t kBlockBytes = 1 << 15;

void appendCompressed(std::string& out, const std::vector<unsigned char>& bytes) {
  // No blocks for no bytes; a last block of 0 bytes in the header means a
  // full one, as VTK reads it.
  const std::size_t blocks = (bytes.size() + kBlockBytes - 1) / kBlockBytes;
  std::vector<uint64_t> header{blocks, kBlockBytes, bytes.size() % kBlockBytes};
  std::string data;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t from = b * kBlockBytes, size = std::min(kBlockBytes, bytes.size() - from);
    uLongf packed = compressBound(uLong(size));
    std::string block(packed, '\0');
    // The fastest level: it writes cube_pull's frames 2x faster than level 6,
    // for 4% more bytes (docs/performance.md).
    const int level = Z_BEST_SPEED;
    if (compress2(reinterpret_cast<Bytef*>(block.data()), &packed, bytes.data() + from, uLong(size), level) != Z_OK)
      throw Error(ErrorKind::Io, "VTU: zlib could not compress a block");
    header.push_back(packed);
    data.append(block.data(), packed);
  }
  out.append(reinterpret_cast<const char*>(header.data()), header.size() * sizeof(uint64_t));
  out += data;
}

std::string dataArray(const VtuArray& a, VtuEncoding encoding, std::size_t offset) {
  std::string tag = std::string("<DataArray type=\"") + a.type + "\"";
  if (a.name) tag += std::string(" Name=\"") + a.name + "\"";
  if (a.components > 1) tag += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  if (encoding == VtuEncoding::Ascii) return tag + " format=\"ascii\">\n";
  return tag + " format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

}  // namespace

std::string tetsVtuText(const TetMesh& mesh, std::span<const Vec3f> positions, std::span<const Vec3f> velocities,
                        std::span<const uint32_t> tetPiece, VtuEncoding encoding) {
  // Points: every vertex (invalid ones too, so ids match the mesh); cells:
  // valid tets only.
  std::vector<uint32_t> numbered;
  if (tetPiece.size() != mesh.tetCount()) {
    numbered = computePieces(mesh, nullptr);
    tetPiece = numbered;
  }
  const std::size_t cells = mesh.validTetCount();
  VtuArray velocity{"Float32", "velocity", 3, {}}, rest{"Float32", "rest_position", 3, {}};
  VtuArray piece{"UInt32", "piece", 1, {}}, points{"Float32", nullptr, 3, {}};
  VtuArray connectivity{"Int32", "connectivity", 1, {}}, offsets{"Int32", "offsets", 1, {}};
  VtuArray types{"UInt8", "types", 1, {}};
  for (const Vec3f& v : velocities) putVec(velocity, v);
  for (const Vec3f& v : mesh.restPos) putVec(rest, v);
  for (const Vec3f& p : positions) putVec(points, p);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    put(piece, tetPiece[t]);
    for (uint32_t v : mesh.tets[t]) put(connectivity, int32_t(v));
  }
  for (std::size_t i = 1; i <= cells; ++i) {
    put(offsets, int32_t(i * 4));
    put(types, uint8_t(10));  // VTK_TETRA
  }

  const bool ascii = encoding == VtuEncoding::Ascii;
  std::string out, appended;
  out.reserve(ascii ? positions.size() * 90 + cells * 60 + 1024 : 1024);
  auto array = [&](const VtuArray& a) {
    out += dataArray(a, encoding, appended.size());
    if (ascii) {
      appendAscii(out, a);
      out += "</DataArray>\n";
    } else {
      appendCompressed(appended, a.bytes);
    }
  };
  out += "<?xml version=\"1.0\"?>\n";
  out += ascii ? "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
               : "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
                 "compressor=\"vtkZLibDataCompressor\">\n";
  out += "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(positions.size()) + "\" NumberOfCells=\"" +
         std::to_string(cells) + "\">\n";
  out += "<PointData Vectors=\"velocity\">\n";
  array(velocity);
  array(rest);
  out += "</PointData>\n<CellData Scalars=\"piece\">\n";
  array(piece);
  out += "</CellData>\n<Points>\n";
  array(points);
  out += "</Points>\n<Cells>\n";
  array(connectivity);
  array(offsets);
  array(types);
  out += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  if (!ascii) out += "<AppendedData encoding=\"raw\">\n_" + appended + "\n</AppendedData>\n";
  out += "</VTKFile>\n";
  return out;
}

std::string pvdText(const std::vector<std::pair<double, std::string>>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  char buf[512];
  for (const auto& [time, file] : entries) {
    std::snprintf(buf, sizeof buf, "<DataSet timestep=\"%.9g\" part=\"0\" file=\"%s\"/>\n", time, file.c_str());
    out += buf;
  }
  out += "</Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace csmfrac
