// libFuzzer target: Gmsh .msh, ASCII 2.2 and 4.1 (readGmsh), then the mesh
// checks every loaded mesh goes through (buildTetMesh, reorderMorton).
#include "csmfrac/mesh_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace csmfrac;
  fuzz::refuseOnlyWithErrors([&] {
    fuzz::checkAndBuild(readGmsh(fuzz::writeInput("input.msh", fuzz::asText(data, size))));
  });
  return 0;
}
