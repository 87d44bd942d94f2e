// libFuzzer target: `--set key.path=value` overrides (applySceneOverrides,
// through parseScene, so that every override is also validated the way the
// CLI validates it). Each line of the input is one override, applied to a
// fixed scene that has every section and arrays to index into, so the
// fuzzer spends its time on paths and values rather than on the scene.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "csmfrac/scene.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr const char* kBaseScene = R"({
  "name": "base", "description": "fuzz base", "frames": 10,
  "mesh": {"generator": "grid_box", "origin": [0, 0, 0], "size": [1, 1, 1], "cells": [2, 2, 2]},
  "material": {"density": 1000, "alpha": 0.9, "iterations": 10, "damping": 0},
  "solver": {"sweep": "gauss_seidel", "backend": "cpu", "dt": 0.01, "gravity": [0, -9.81, 0], "threads": 1},
  "fracture": {"enabled": true, "mode": "thesis", "threshold": 1.5, "cooldown_steps": 10},
  "handles": [
    {"name": "top", "type": "fixed", "select": {"box": {"min": [-1, 0.9, -1], "max": [2, 2, 2]}}},
    {"name": "pull", "type": "scripted", "select": {"ids": [0, 1, 2]},
     "keyframes": [{"t": 0, "offset": [0, 0, 0]}, {"t": 1, "offset": [0, -1, 0], "angle": 10}]},
    {"name": "push", "type": "force", "select": {"sphere": {"center": [0, 0, 0], "radius": 0.5}},
     "force": [1, 0, 0], "start": 0, "end": 1}
  ],
  "output": {"every": 1, "surface_obj": true, "rest_obj": false, "vtu": false}
})";

// One override per line; a last line without text (the file's final
// newline) is not an override.
std::vector<std::string> splitLines(std::string_view input) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < input.size()) {
    const std::size_t end = std::min(input.find('\n', start), input.size());
    lines.emplace_back(input.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace csmfrac;
  const std::vector<std::string> overrides = splitLines(fuzz::asText(data, size));
  fuzz::refuseOnlyWithErrors([&] { parseScene(kBaseScene, "fuzz.json", "scenes", overrides); });
  return 0;
}
