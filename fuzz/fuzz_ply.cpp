// libFuzzer target: PLY surfaces, ascii and both binary byte orders (readSurface -> io::readPly).
#include "csmfrac/mesh_io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace csmfrac;
  fuzz::refuseOnlyWithErrors([&] {
    fuzz::checkSurface(readSurface(fuzz::writeInput("input.ply", fuzz::asText(data, size))));
  });
  return 0;
}
