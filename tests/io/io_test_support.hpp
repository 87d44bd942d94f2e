// Shared by the reader, writer and generator tests: fixture files in a
// per-test temp directory, the error-message capture, and the mesh
// invariants every loaded or generated mesh must satisfy.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac::test {

// A fresh, empty directory for one test's fixture files.
inline std::filesystem::path freshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("csmfrac_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string writeFile(const std::filesystem::path& dir, const std::string& name, const std::string& bytes) {
  const std::filesystem::path path = dir / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  EXPECT_TRUE(out.good()) << "could not write fixture " << path;
  return path.string();
}

// The closed unit cube [0,1]^3 plus `offset`, as 12 outward triangles.
inline TriangleSurface cubeSurface(const Vec3d& offset = {0, 0, 0}, const std::string& source = "test cube") {
  TriangleSurface s;
  for (uint32_t c = 0; c < 8; ++c) {
    s.points.push_back(Vec3d{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)} + offset);
  }
  const uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  s.source = source;
  return s;
}

// The message of the csmfrac::Error that `f` throws ("" and a test failure
// when it throws none); `kind` receives the error kind.
template <typename F>
std::string errorMessage(F&& f, ErrorKind* kind = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (kind) *kind = e.kind();
    return e.what();
  }
  ADD_FAILURE() << "expected a csmfrac::Error";
  return {};
}

// Mass is density times volume, the valid boundary is closed and wound
// outward, and it encloses exactly the tets' volume.
inline void expectConsistentMesh(const TetMesh& mesh, double density, double expectedVolume,
                                 double volumeTolerance = 1e-6) {
  const double volume = totalRestVolume(mesh);
  EXPECT_NEAR(volume, expectedVolume, volumeTolerance * expectedVolume);
  EXPECT_NEAR(totalMass(mesh), density * volume, 1e-5 * density * volume);
  const BoundarySurface boundary = extractBoundary(mesh);
  EXPECT_FALSE(boundary.triangles.empty());
  EXPECT_TRUE(isClosedOriented(boundary.triangles));
  const double enclosed = enclosedVolume(mesh.restPos, boundary.triangles);
  EXPECT_NEAR(enclosed, volume, 1e-6 * volume);
  for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
    const Tet& tet = mesh.tets[t];
    EXPECT_GT(signedTetVolume(mesh.restPos[tet[0]], mesh.restPos[tet[1]], mesh.restPos[tet[2]],
                              mesh.restPos[tet[3]]),
              0.0)
        << "tet " << t;
  }
}

}  // namespace csmfrac::test
