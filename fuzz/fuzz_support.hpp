// What every fuzz target shares: where a reader that takes a path finds the
// fuzzer's bytes, and what counts as a correct refusal. A target runs its
// reader inside refuseOnlyWithErrors(): a csmfrac::Error is the reader saying
// no, and is fine as long as its message keeps the one-line promise
// (docs/reliability.md, "Messages"); any other exception escapes, and a
// crash, a sanitizer report or that escape is a finding.
//
// The same target sources build two ways: with clang's libFuzzer
// (-DCSMFRAC_FUZZ=ON, `make fuzz`) and with the normal compiler into the
// replay programs that ctest runs over fuzz/corpus and fuzz/regressions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "csmfrac/error.hpp"
#include "csmfrac/mesh_io.hpp"
#include "csmfrac/tet_mesh.hpp"

namespace csmfrac::fuzz {

// Writes `bytes` to `name` in this process's own temporary folder (under
// $TMPDIR, else /dev/shm, else /tmp; removed at exit) and returns its path.
// Each input overwrites the last one of the same name.
std::string writeInput(const std::string& name, std::string_view bytes);

// The folder writeInput() writes into.
const std::string& inputDir();

// Aborts, printing the message escaped, unless `message` is one line free of
// control bytes (no byte below 0x20, no 0x7f).
void requireOneLine(const char* message);

// Runs `read`; a csmfrac::Error it throws is checked by requireOneLine and
// then swallowed, anything else propagates.
template <typename F>
void refuseOnlyWithErrors(F&& read) {
  try {
    read();
  } catch (const Error& e) {
    requireOneLine(e.what());
  }
}

// Aborts, naming `what`, when `holds` is false: for properties of what a
// reader accepted (indices in range, finite points), where a silent wrong
// answer would be a finding too.
void require(bool holds, const char* what);

// Checks what a tet mesh reader returned (every corner in range, one source
// line per tet, finite points) and then builds it, as loading a scene does.
void checkAndBuild(const RawTetMesh& raw);

// Checks what a surface reader returned: at least one triangle, every corner
// in range, finite points.
void checkSurface(const TriangleSurface& surface);

// The input as text, for the readers that take text.
inline std::string_view asText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace csmfrac::fuzz
