// Gmsh .msh reader, ASCII format versions 2.2 and 4.1 (Gmsh reference
// manual, "MSH file format"). Only what a tet simulation needs is read:
// $MeshFormat, $Nodes and the 4- and 10-node tetrahedra of $Elements. Every
// other section and element type (surface triangles, lines, physical names,
// entities) is skipped, because Gmsh writes them by default and a user should
// not have to strip them before loading a volume mesh.
#include <string>
#include <unordered_map>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "io/text_lines.hpp"

namespace csmfrac {
namespace {

constexpr int64_t kTet4 = 4;
constexpr int64_t kTet10 = 11;

int64_t cornerCount(int64_t elementType) { return elementType == kTet4 ? 4 : 10; }
bool isTet(int64_t elementType) { return elementType == kTet4 || elementType == kTet10; }

enum class MshVersion { V2, V41 };

class GmshReader {
 public:
  explicit GmshReader(const std::string& path) : m_in(io::readFileBytes(path), path, '\0') {
    m_raw.source = path;
  }

  RawTetMesh read() {
    if (!m_in.next()) m_in.fail("empty file, expected $MeshFormat");
    do {
      const std::string_view section = m_in.token(0);
      if (section.empty() || section.front() != '$') {
        m_in.fail("expected a section start such as $Nodes, found '" + std::string(section) + "'");
      }
      if (section == "$MeshFormat") {
        readFormat();
      } else if (section == "$Nodes") {
        requireFormat(section);
        if (m_version == MshVersion::V2) readNodes2();
        else readNodes41();
        expectEnd("$EndNodes");
        m_haveNodes = true;
      } else if (section == "$Elements") {
        requireFormat(section);
        if (!m_haveNodes) m_in.fail("$Elements before $Nodes");
        if (m_version == MshVersion::V2) readElements2();
        else readElements41();
        expectEnd("$EndElements");
      } else {
        skipSection(std::string(section));
      }
    } while (m_in.next());

    if (!m_haveFormat) m_in.fail("no $MeshFormat section");
    if (m_raw.tets.empty()) {
      throw Error(ErrorKind::Mesh,
                  locate(m_raw.source, 0, "no tetrahedra (element type 4 or 11) in the file"));
    }
    return std::move(m_raw);
  }

 private:
  void readFormat() {
    if (!m_in.next()) m_in.fail("truncated $MeshFormat");
    if (m_in.size() != 3) m_in.fail("bad $MeshFormat line, expected \"<version> <file-type> <data-size>\"");
    const double version = m_in.real(0, "format version");
    const int64_t fileType = m_in.integer(1, "file type");
    // Checked before the version so that any binary file gets the useful hint.
    if (fileType == 1) m_in.fail("binary .msh is not supported, save as ASCII");
    if (fileType != 0) m_in.fail("bad file type " + std::to_string(fileType) + " (0 is ASCII)");
    m_in.integer(2, "data size");
    if (version >= 2.0 && version < 3.0) {
      m_version = MshVersion::V2;
    } else if (m_in.token(0) == "4.1") {
      m_version = MshVersion::V41;
    } else {
      m_in.fail("unsupported Gmsh format version " + std::string(m_in.token(0)) + " (supported: 2.2 and 4.1)");
    }
    m_haveFormat = true;
    expectEnd("$EndMeshFormat");
  }

  void requireFormat(std::string_view section) {
    if (!m_haveFormat) m_in.fail(std::string(section) + " before $MeshFormat");
  }

  // Moves to the next data line of a section; a '$' line or the end of the
  // file there means the counts in the section header promised more.
  void nextData(const char* what, int64_t expected, int64_t found) {
    if (!m_in.next() || m_in.token(0).front() == '$') {
      m_in.fail("truncated section: expected " + std::to_string(expected) + " " + what + ", found " +
                std::to_string(found));
    }
  }

  void expectEnd(const char* marker) {
    if (!m_in.next()) m_in.fail(std::string("unexpected end of file, expected ") + marker);
    if (m_in.token(0) != marker) {
      m_in.fail(std::string("expected ") + marker + ", found '" + std::string(m_in.token(0)) +
                "' (more data than the section header declares?)");
    }
  }

  void skipSection(const std::string& section) {
    const std::string end = "$End" + section.substr(1);
    while (m_in.next()) {
      if (m_in.token(0) == end) return;
    }
    m_in.fail("unterminated section " + section + ", expected " + end);
  }

  int64_t count(std::size_t i, const char* what) {
    const int64_t n = m_in.integer(i, what);
    if (n < 0 || n > int64_t{UINT32_MAX}) m_in.fail("bad " + std::string(what) + " " + std::to_string(n));
    return n;
  }

  void addNode(int64_t tag, std::size_t firstCoordinate) {
    const auto [it, inserted] = m_nodeIndex.emplace(tag, static_cast<uint32_t>(m_raw.points.size()));
    if (!inserted) m_in.fail("duplicate node tag " + std::to_string(tag));
    m_raw.points.push_back({m_in.finiteReal(firstCoordinate, "x coordinate"),
                            m_in.finiteReal(firstCoordinate + 1, "y coordinate"),
                            m_in.finiteReal(firstCoordinate + 2, "z coordinate")});
  }

  void addTet(int64_t type, std::size_t firstNode) {
    Tet tet{};
    for (int64_t k = 0; k < cornerCount(type); ++k) {
      const int64_t tag = m_in.integer(firstNode + static_cast<std::size_t>(k), "node tag");
      const auto it = m_nodeIndex.find(tag);
      if (it == m_nodeIndex.end()) m_in.fail("node tag " + std::to_string(tag) + " out of range (not in $Nodes)");
      // 10-node tets list the corners first; edge nodes are dropped.
      if (k < 4) tet[static_cast<std::size_t>(k)] = it->second;
    }
    m_raw.tets.push_back(tet);
    m_raw.tetLine.push_back(m_in.line());
  }

  void readNodes2() {
    if (!m_in.next()) m_in.fail("truncated $Nodes, expected the node count");
    if (m_in.size() != 1) m_in.fail("bad $Nodes header, expected \"<number of nodes>\"");
    const int64_t n = count(0, "node count");
    for (int64_t i = 0; i < n; ++i) {
      nextData("nodes", n, i);
      if (m_in.size() != 4) {
        m_in.fail("node line has " + std::to_string(m_in.size()) + " values, expected 4 (tag x y z)");
      }
      addNode(m_in.integer(0, "node tag"), 1);
    }
  }

  void readElements2() {
    if (!m_in.next()) m_in.fail("truncated $Elements, expected the element count");
    if (m_in.size() != 1) m_in.fail("bad $Elements header, expected \"<number of elements>\"");
    const int64_t n = count(0, "element count");
    for (int64_t i = 0; i < n; ++i) {
      nextData("elements", n, i);
      if (m_in.size() < 3) m_in.fail("element line too short, expected \"<tag> <type> <number of tags> ...\"");
      m_in.integer(0, "element tag");
      const int64_t type = m_in.integer(1, "element type");
      const int64_t tagCount = count(2, "number of element tags");
      if (!isTet(type)) continue;
      const std::size_t expected = 3 + static_cast<std::size_t>(tagCount + cornerCount(type));
      if (m_in.size() != expected) {
        m_in.fail("tetrahedron line has " + std::to_string(m_in.size()) + " values, expected " +
                  std::to_string(expected));
      }
      addTet(type, 3 + static_cast<std::size_t>(tagCount));
    }
  }

  void readNodes41() {
    if (!m_in.next()) m_in.fail("truncated $Nodes, expected its header");
    if (m_in.size() != 4) {
      m_in.fail("bad $Nodes header, expected \"<numEntityBlocks> <numNodes> <minNodeTag> <maxNodeTag>\"");
    }
    const int64_t blocks = count(0, "entity block count");
    const int64_t total = count(1, "node count");
    int64_t found = 0;
    std::vector<int64_t> tags;
    for (int64_t b = 0; b < blocks; ++b) {
      nextData("node entity blocks", blocks, b);
      if (m_in.size() != 4) {
        m_in.fail("bad node block header, expected \"<entityDim> <entityTag> <parametric> <numNodesInBlock>\"");
      }
      const int64_t dim = m_in.integer(0, "entity dimension");
      if (dim < 0 || dim > 3) m_in.fail("entity dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      const int64_t parametric = m_in.integer(2, "parametric flag");
      const int64_t n = count(3, "nodes in block");
      if (found + n > total) {
        m_in.fail("node blocks hold more than the " + std::to_string(total) + " nodes the header declares");
      }
      // Gmsh writes a block's tags first, then its coordinates.
      tags.clear();
      for (int64_t i = 0; i < n; ++i) {
        nextData("node tags in block", n, i);
        if (m_in.size() != 1) m_in.fail("node tag line has " + std::to_string(m_in.size()) + " values, expected 1");
        tags.push_back(m_in.integer(0, "node tag"));
      }
      const std::size_t expected = 3 + (parametric != 0 ? static_cast<std::size_t>(dim) : 0);
      for (int64_t i = 0; i < n; ++i) {
        nextData("node coordinates in block", n, i);
        if (m_in.size() != expected) {
          m_in.fail("node coordinate line has " + std::to_string(m_in.size()) + " values, expected " +
                    std::to_string(expected));
        }
        addNode(tags[static_cast<std::size_t>(i)], 0);
      }
      found += n;
    }
    if (found != total) {
      m_in.fail("node blocks hold " + std::to_string(found) + " nodes, the header declares " + std::to_string(total));
    }
  }

  void readElements41() {
    if (!m_in.next()) m_in.fail("truncated $Elements, expected its header");
    if (m_in.size() != 4) {
      m_in.fail("bad $Elements header, expected \"<numEntityBlocks> <numElements> <minTag> <maxTag>\"");
    }
    const int64_t blocks = count(0, "entity block count");
    const int64_t total = count(1, "element count");
    int64_t found = 0;
    for (int64_t b = 0; b < blocks; ++b) {
      nextData("element entity blocks", blocks, b);
      if (m_in.size() != 4) {
        m_in.fail("bad element block header, expected \"<entityDim> <entityTag> <elementType> <numElementsInBlock>\"");
      }
      const int64_t type = m_in.integer(2, "element type");
      const int64_t n = count(3, "elements in block");
      if (found + n > total) {
        m_in.fail("element blocks hold more than the " + std::to_string(total) + " elements the header declares");
      }
      for (int64_t i = 0; i < n; ++i) {
        nextData("elements in block", n, i);
        if (!isTet(type)) continue;
        const std::size_t expected = 1 + static_cast<std::size_t>(cornerCount(type));
        if (m_in.size() != expected) {
          m_in.fail("tetrahedron line has " + std::to_string(m_in.size()) + " values, expected " +
                    std::to_string(expected));
        }
        m_in.integer(0, "element tag");
        addTet(type, 1);
      }
      found += n;
    }
    if (found != total) {
      m_in.fail("element blocks hold " + std::to_string(found) + " elements, the header declares " +
                std::to_string(total));
    }
  }

  io::TextLines m_in;
  RawTetMesh m_raw;
  std::unordered_map<int64_t, uint32_t> m_nodeIndex;
  MshVersion m_version = MshVersion::V2;
  bool m_haveFormat = false;
  bool m_haveNodes = false;
};

}  // namespace

RawTetMesh readGmsh(const std::string& path) { return GmshReader(path).read(); }

}  // namespace csmfrac
