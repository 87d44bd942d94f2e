// TetGen .node/.ele files (the format of the tetgen program, see its manual
// §5.2). Reading is strict about counts: the headers declare how many values
// each line carries, and a mismatch almost always means the file was cut or
// the header is wrong, so it is reported at the line where it shows rather
// than silently reading shifted columns.
#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/mesh_io.hpp"
#include "io/text_lines.hpp"

namespace csmfrac {
namespace {

// TetGen output files commonly hold hundreds of thousands of lines; reserving
// from the header helps, but a corrupt header must not allocate gigabytes.
constexpr std::size_t kMaxReserve = std::size_t{1} << 20;
// Far more than any real file carries; keeps the per-line value count
// ("4 + attributes + markers") from overflowing.
constexpr int64_t kMaxAttributes = 1000000;

std::string attributeCountProblem(int64_t attributes) {
  return "bad attribute count " + std::to_string(attributes) + " in header (must be 0 to " +
         std::to_string(kMaxAttributes) + ")";
}

std::string tetGenBase(const std::string& path) {
  const std::string extension = io::fileExtension(path);
  if (extension == ".node" || extension == ".ele") return path.substr(0, path.size() - extension.size());
  return path;
}

struct NodeFile {
  std::vector<Vec3d> points;
  int64_t firstIndex = 0;
};

NodeFile readNodeFile(const std::string& path) {
  io::TextLines in(io::readFileBytes(path), path, '#');
  if (!in.next()) in.fail("empty file, expected the .node header \"<points> 3 <attributes> <markers>\"");
  if (in.size() > 4) {
    in.fail("bad .node header: " + std::to_string(in.size()) +
            " values, expected \"<points> <dimension> <attributes> <markers>\"");
  }
  // TetGen itself lets the trailing header fields default; so do we.
  const int64_t count = in.integer(0, "point count");
  const int64_t dimension = in.size() > 1 ? in.integer(1, "dimension") : 3;
  const int64_t attributes = in.size() > 2 ? in.integer(2, "attribute count") : 0;
  const int64_t markers = in.size() > 3 ? in.integer(3, "boundary marker flag") : 0;
  if (count < 0 || count > int64_t{UINT32_MAX}) in.fail("bad point count " + std::to_string(count) + " in header");
  if (dimension != 3) in.fail("wrong dimension " + std::to_string(dimension) + " in header, only 3 is supported");
  if (attributes < 0 || attributes > kMaxAttributes) in.fail(attributeCountProblem(attributes));
  if (markers != 0 && markers != 1) {
    in.fail("bad boundary marker flag " + std::to_string(markers) + " in header (must be 0 or 1)");
  }

  const std::size_t expected = 4 + static_cast<std::size_t>(attributes + markers);
  NodeFile nodes;
  nodes.points.reserve(std::min(static_cast<std::size_t>(count), kMaxReserve));
  for (int64_t i = 0; i < count; ++i) {
    if (!in.next()) {
      in.fail("truncated file: header declares " + std::to_string(count) + " points, found " + std::to_string(i));
    }
    if (in.size() != expected) {
      in.fail("point line has " + std::to_string(in.size()) + " values, expected " + std::to_string(expected) +
              " (index, x, y, z, " + std::to_string(attributes) + " attributes, " + std::to_string(markers) +
              " boundary markers as the header declares)");
    }
    const int64_t index = in.integer(0, "point index");
    if (i == 0) {
      if (index != 0 && index != 1) in.fail("first point index must be 0 or 1, found " + std::to_string(index));
      nodes.firstIndex = index;
    } else if (index != nodes.firstIndex + i) {
      in.fail("point index " + std::to_string(index) + " out of sequence, expected " +
              std::to_string(nodes.firstIndex + i));
    }
    nodes.points.push_back({in.finiteReal(1, "x coordinate"), in.finiteReal(2, "y coordinate"),
                            in.finiteReal(3, "z coordinate")});
    for (std::size_t k = 4; k < expected; ++k) in.real(k, "point attribute or marker");
  }
  if (in.next()) in.fail("unexpected data after the " + std::to_string(count) + " points declared in the header");
  return nodes;
}

void readEleFile(const std::string& path, const NodeFile& nodes, RawTetMesh& raw) {
  io::TextLines in(io::readFileBytes(path), path, '#');
  if (!in.next()) in.fail("empty file, expected the .ele header \"<tetrahedra> <nodes per tet> <attributes>\"");
  if (in.size() > 3) {
    in.fail("bad .ele header: " + std::to_string(in.size()) +
            " values, expected \"<tetrahedra> <nodes per tet> <attributes>\"");
  }
  const int64_t count = in.integer(0, "tetrahedron count");
  const int64_t corners = in.size() > 1 ? in.integer(1, "nodes per tetrahedron") : 4;
  const int64_t attributes = in.size() > 2 ? in.integer(2, "attribute count") : 0;
  if (count < 0 || count > int64_t{UINT32_MAX}) {
    in.fail("bad tetrahedron count " + std::to_string(count) + " in header");
  }
  if (corners != 4 && corners != 10) {
    in.fail("unsupported " + std::to_string(corners) + " nodes per tetrahedron in header (must be 4 or 10)");
  }
  if (attributes < 0 || attributes > kMaxAttributes) in.fail(attributeCountProblem(attributes));

  const std::size_t expected = 1 + static_cast<std::size_t>(corners + attributes);
  const int64_t first = nodes.firstIndex;
  const int64_t last = first + static_cast<int64_t>(nodes.points.size()) - 1;
  raw.tets.reserve(std::min(static_cast<std::size_t>(count), kMaxReserve));
  raw.tetLine.reserve(raw.tets.capacity());
  for (int64_t i = 0; i < count; ++i) {
    if (!in.next()) {
      in.fail("truncated file: header declares " + std::to_string(count) + " tetrahedra, found " +
              std::to_string(i));
    }
    if (in.size() != expected) {
      in.fail("tetrahedron line has " + std::to_string(in.size()) + " values, expected " +
              std::to_string(expected) + " (index, " + std::to_string(corners) + " nodes, " +
              std::to_string(attributes) + " attributes as the header declares)");
    }
    const int64_t index = in.integer(0, "tetrahedron index");
    // TetGen numbers its tets in order from the .node file's first index.
    if (index != first + i) {
      in.fail("tetrahedron index " + std::to_string(index) + ", expected " + std::to_string(first + i) +
              " (tets are numbered in order from " + std::to_string(first) + ")");
    }
    Tet tet{};
    // Second-order tets list their 4 corners first; the edge nodes are dropped.
    for (std::size_t k = 0; k < static_cast<std::size_t>(corners); ++k) {
      const int64_t v = in.integer(1 + k, "vertex index");
      if (v < first || v > last) {
        in.fail("vertex index " + std::to_string(v) + " out of range " + std::to_string(first) + ".." +
                std::to_string(last) + " (" + std::to_string(nodes.points.size()) + " points in the .node file)");
      }
      if (k < 4) tet[k] = static_cast<uint32_t>(v - first);
    }
    for (std::size_t k = 1 + static_cast<std::size_t>(corners); k < expected; ++k) in.real(k, "tetrahedron attribute");
    raw.tets.push_back(tet);
    raw.tetLine.push_back(in.line());
  }
  if (in.next()) {
    in.fail("unexpected data after the " + std::to_string(count) + " tetrahedra declared in the header");
  }
}

// printf-style append, so the in-memory text matches what fprintf wrote.
// printf-style append, so the text built in memory reads exactly as the
// files the tetgen program writes (and as this writer always wrote them).
[[gnu::format(printf, 2, 3)]] void appendFormatted(std::string& text, const char* format, ...) {
  char line[160];
  std::va_list args;
  va_start(args, format);
  const int length = std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  if (length > 0) text.append(line, std::min(static_cast<std::size_t>(length), sizeof line - 1));
}

}  // namespace

RawTetMesh readTetGen(const std::string& path) {
  const std::string base = tetGenBase(path);
  const NodeFile nodes = readNodeFile(base + ".node");
  RawTetMesh raw;
  raw.source = base + ".ele";  // tetLine numbers refer to this file
  readEleFile(raw.source, nodes, raw);
  raw.points = nodes.points;
  return raw;
}

TetGenFileNames tetGenFileNames(const std::string& path) {
  const std::string base = tetGenBase(path);
  return {base + ".node", base + ".ele"};
}

void writeTetGen(const TetMesh& mesh, const std::string& path) {
  const TetGenFileNames names = tetGenFileNames(path);
  std::vector<uint32_t> newIndex(mesh.vertexCount(), kInvalidIndex);
  std::size_t vertexCount = 0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (mesh.vertexValid[v]) newIndex[v] = static_cast<uint32_t>(vertexCount++);
  }

  // Remap and check every tet before touching the disk, so a bad mesh
  // leaves no half-written pair of files behind.
  std::vector<Tet> tets;
  tets.reserve(mesh.tetCount());
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    if (!mesh.tetValid[t]) continue;
    Tet out{};
    for (int k = 0; k < 4; ++k) {
      const uint32_t v = mesh.tets[t][k];
      out[k] = v < newIndex.size() ? newIndex[v] : kInvalidIndex;
      if (out[k] == kInvalidIndex) {
        throw Error(ErrorKind::Usage, locate(names.ele, 0,
                                             "valid tet " + std::to_string(t) + " uses invalid vertex " +
                                                 std::to_string(v)));
      }
    }
    tets.push_back(out);
  }

  std::string nodeText;
  appendFormatted(nodeText, "%zu 3 0 0\n", vertexCount);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    if (newIndex[v] == kInvalidIndex) continue;
    // %.9g is enough digits for any float to read back bit for bit.
    const Vec3f& p = mesh.restPos[v];
    appendFormatted(nodeText, "%u %.9g %.9g %.9g\n", newIndex[v], double(p.x), double(p.y), double(p.z));
  }
  std::string eleText;
  appendFormatted(eleText, "%zu 4 0\n", tets.size());
  for (std::size_t t = 0; t < tets.size(); ++t) {
    appendFormatted(eleText, "%zu %u %u %u %u\n", t, tets[t][0], tets[t][1], tets[t][2], tets[t][3]);
  }

  // Each file is replaced atomically, .ele first. If the .ele cannot be
  // written, both old files stay as they were. Only if the .ele was replaced
  // and the .node then fails does the pair mismatch (new .ele, old .node);
  // the error names the .node, and writing again repairs it.
  // A target that exists but is no file (a directory, say) would fail only
  // after the other was replaced: checked for both first.
  for (const std::string* name : {&names.ele, &names.node}) requireWritableFile(*name);
  writeFileAtomic(names.ele, eleText);
  writeFileAtomic(names.node, nodeText);
}

}  // namespace csmfrac
