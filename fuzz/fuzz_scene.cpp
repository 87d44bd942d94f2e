// libFuzzer target: scene JSON text (parseScene: syntax, duplicate keys and
// the whole schema). parseScene reads no files (a mesh file is only named),
// so the input is passed as text.
#include <string>

#include "csmfrac/scene.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace csmfrac;
  const std::string text(fuzz::asText(data, size));
  fuzz::refuseOnlyWithErrors([&] {
    const Scene scene = parseScene(text, "fuzz.json", "scenes");
    fuzz::require(!scene.name.empty(), "an accepted scene has a name");
    fuzz::require(scene.frames >= 1, "an accepted scene runs at least one frame");
  });
  return 0;
}
