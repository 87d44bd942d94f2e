#include "fuzz_support.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace csmfrac::fuzz {
namespace {

namespace fs = std::filesystem;

// /dev/shm first: the readers open the file once per input, many thousand
// times a second, and a RAM-backed folder keeps that off the disk.
std::string tempRoot() {
  if (const char* tmp = std::getenv("TMPDIR"); tmp && *tmp) return tmp;
  std::error_code ec;
  if (fs::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0) return "/dev/shm";
  return "/tmp";
}

// Made on first use, one per process (so parallel fuzzers and ctest -j never
// share a file), and removed when the process exits normally. After a crash
// it stays, holding only the input that crashed.
class InputDir {
 public:
  InputDir() {
    std::string pattern = tempRoot() + "/csmfrac-fuzz-XXXXXX";
    if (!::mkdtemp(pattern.data())) {
      std::perror(("fuzz: cannot make a temporary folder " + pattern).c_str());
      std::abort();
    }
    m_path = pattern;
  }
  ~InputDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  const std::string& path() const { return m_path; }

 private:
  std::string m_path;
};

void printEscaped(const char* text) {
  for (const char* c = text; *c; ++c) {
    const auto byte = static_cast<unsigned char>(*c);
    if (byte < 0x20 || byte == 0x7f) std::fprintf(stderr, "<0x%02x>", byte);
    else std::fputc(*c, stderr);
  }
  std::fputc('\n', stderr);
}

}  // namespace

const std::string& inputDir() {
  static const InputDir dir;
  return dir.path();
}

std::string writeInput(const std::string& name, std::string_view bytes) {
  const std::string path = inputDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write the input to %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void requireOneLine(const char* message) {
  for (const char* c = message; *c; ++c) {
    const auto byte = static_cast<unsigned char>(*c);
    if (byte < 0x20 || byte == 0x7f) {
      std::fprintf(stderr, "fuzz: a csmfrac::Error message is not one clean line (byte 0x%02x at %td):\n", byte,
                   c - message);
      printEscaped(message);
      std::abort();
    }
  }
}

void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "fuzz: an accepted input broke a promise: %s\n", what);
  std::abort();
}

void checkSurface(const TriangleSurface& surface) {
  require(!surface.triangles.empty(), "readSurface returns triangles");
  for (const Vec3d& p : surface.points) {
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "finite surface points");
  }
  for (const Tri& tri : surface.triangles) {
    for (uint32_t v : tri) require(v < surface.points.size(), "triangle corners in range");
  }
  require(surface.triangleTexcoords.empty() || surface.triangleTexcoords.size() == surface.triangles.size(),
          "texture coordinates for no triangle or for every one");
  for (const auto& corners : surface.triangleTexcoords)
    for (uint32_t t : corners) require(t == kInvalidIndex || t < surface.texcoords.size(), "texture coordinates in range");
  for (const TexCoord& uv : surface.texcoords) require(std::isfinite(uv[0]) && std::isfinite(uv[1]), "finite UVs");
}

void checkAndBuild(const RawTetMesh& raw) {
  require(raw.tetLine.size() == raw.tets.size(), "one source line per tet");
  for (const Vec3d& p : raw.points) {
    require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "finite points");
  }
  for (const Tet& tet : raw.tets) {
    for (uint32_t v : tet) require(v < raw.points.size(), "tet corners in range");
  }
  const TetMesh mesh = buildTetMesh(raw);
  require(mesh.tetCount() == raw.tets.size() && mesh.vertexCount() == raw.points.size(),
          "buildTetMesh keeps every tet and vertex");
  // The Morton renumbering runs on every loaded mesh that asks for it; on a
  // mesh buildTetMesh accepted it must give a permutation.
  RawTetMesh reordered = raw;
  const std::vector<uint32_t> newIds = reorderMorton(reordered);
  if (newIds.empty()) return;
  require(newIds.size() == raw.points.size(), "reorderMorton maps every vertex");
  std::vector<uint8_t> seen(newIds.size(), 0);
  for (uint32_t id : newIds) {
    require(id < seen.size() && !seen[id], "reorderMorton gives a permutation");
    seen[id] = 1;
  }
}

}  // namespace csmfrac::fuzz
