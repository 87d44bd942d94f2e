// Meshes made in code (the mesh layer): a single tet, a structured grid
// box, and a box tetrahedralized by the TetGen library.
#pragma once

#include <string>

#include "csmfrac/tet_mesh.hpp"

namespace csmfrac {

inline constexpr const char* kDefaultTetGenSwitches = "pq1.414";

// The budget TetGen runs under (it runs in a child process, which is
// killed past it, and which dies with csmfrac): wall-clock seconds and
// memory in MB (0: half of the machine's memory). The names are what
// messages call each budget (a scene key, or a command-line option).
// The smallest memory budget accepted: TetGen needs its 64 MiB thread stack
// and working room beyond that.
inline constexpr double kMinTetGenMemoryMb = 128.0;

struct TetGenLimits {
  double seconds = 600.0;
  double memoryMb = 0.0;
  std::string secondsName = "mesh.tetgen_seconds";
  std::string memoryName = "mesh.tetgen_memory_mb";
};

RawTetMesh makeSingleTet(double edgeLength = 1.0);  // regular tet standing on a face, apex up (+y)
// Structured grid box without TetGen: nx*ny*nz cells of 6 tets each,
// spanning [origin, origin + size].
RawTetMesh makeGridBox(const Vec3d& origin, const Vec3d& size, int nx, int ny, int nz);
// Box [origin, origin + size] tetrahedralized by TetGen with `switches`.
RawTetMesh makeTetGenBox(const Vec3d& origin, const Vec3d& size, const std::string& switches,
                         const TetGenLimits& limits = {});

}  // namespace csmfrac
