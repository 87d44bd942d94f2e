// The colours of a rendered frame, shared by the renderer, the viewer and
// the tests that look for them in the pixels.
#pragma once

#include <array>
#include <cstdint>

namespace csmfrac::render {

struct Rgb {
  float r, g, b;
};

inline constexpr Rgb kBackground{0.16f, 0.17f, 0.20f};
inline constexpr Rgb kSurfaceColor{0.66f, 0.71f, 0.80f};  // the object's outer surface
inline constexpr Rgb kCrackColor{0.95f, 0.46f, 0.16f};    // faces a crack opened
inline constexpr Rgb kGridColor{0.34f, 0.35f, 0.39f};

// Pieces in distinct colours (render --pieces, viewer toggle), by piece id.
inline Rgb pieceColor(uint32_t piece) {
  static constexpr std::array<Rgb, 8> kPalette{{{0.55f, 0.70f, 0.90f},
                                                {0.60f, 0.85f, 0.55f},
                                                {0.90f, 0.80f, 0.45f},
                                                {0.80f, 0.60f, 0.90f},
                                                {0.50f, 0.85f, 0.85f},
                                                {0.90f, 0.60f, 0.65f},
                                                {0.75f, 0.75f, 0.60f},
                                                {0.60f, 0.65f, 0.95f}}};
  return kPalette[piece % kPalette.size()];
}

}  // namespace csmfrac::render
