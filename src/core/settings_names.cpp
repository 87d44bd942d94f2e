// The spellings of the settings enums. They are the words scene files use
// (docs/scenes.md), so the scene reader parses with these same strings and
// summaries print them back unchanged.

#include "csmfrac/settings.hpp"

namespace csmfrac {

const char* toString(SweepType s) {
  switch (s) {
    case SweepType::GaussSeidel: return "gauss_seidel";
    case SweepType::Jacobi: return "jacobi";
    case SweepType::ColoredGaussSeidel: return "gauss_seidel_colored";
  }
  return "unknown";
}

const char* toString(Backend b) {
  switch (b) {
    case Backend::Cpu: return "cpu";
    case Backend::Vulkan: return "vulkan";
    case Backend::Auto: return "auto";
  }
  return "unknown";
}

const char* toString(FractureMode m) {
  switch (m) {
    case FractureMode::Thesis: return "thesis";
    case FractureMode::Multi: return "multi";
  }
  return "unknown";
}

}  // namespace csmfrac
