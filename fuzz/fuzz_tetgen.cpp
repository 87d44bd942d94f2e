// libFuzzer target: TetGen .node/.ele pairs (readTetGen), then the mesh
// checks every loaded mesh goes through (buildTetMesh, reorderMorton).
//
// One input holds both files: the .node text, a line "@@ele", then the .ele
// text. The marker is a line of its own so that a corpus file reads like
// the two files one after the other; an input without it has an empty
// .ele, which the reader must refuse.
#include <string_view>

#include "csmfrac/mesh_io.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::string_view kEleMarker = "\n@@ele\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace csmfrac;
  const std::string_view input = fuzz::asText(data, size);
  const std::size_t marker = input.find(kEleMarker);
  const std::string_view node = input.substr(0, marker);
  const std::string_view ele =
      marker == std::string_view::npos ? std::string_view() : input.substr(marker + kEleMarker.size());
  fuzz::writeInput("input.node", node);
  fuzz::writeInput("input.ele", ele);
  fuzz::refuseOnlyWithErrors([&] { fuzz::checkAndBuild(readTetGen(fuzz::inputDir() + "/input.node")); });
  return 0;
}
