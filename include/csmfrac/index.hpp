// The one "no index" value: a vertex in no piece, a removed vertex or tet,
// a vertex without a cluster. Every index array that can hold "none" uses
// it, so a reader never has to know which spelling a file chose.
#pragma once

#include <cstdint>

namespace csmfrac {

inline constexpr uint32_t kInvalidIndex = UINT32_MAX;

}  // namespace csmfrac
