// RGB images: PNG files (stb_image_write, written atomically) and the
// contact sheet, a grid of a few frames scaled down.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace csmfrac::render {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // top row first

  const uint8_t* pixel(int x, int y) const { return rgb.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3; }
};

// Writes next to `path` and renames over it; throws csmfrac::Error (Io).
void writePng(const std::string& path, const Image& image);
// Reads a PNG (or any format stb_image reads) as RGB; throws csmfrac::Error.
Image readImage(const std::string& path);

// `image` shrunk by an integer factor (the mean of each factor x factor block).
Image shrink(const Image& image, int factor);

// Writes `text` (ASCII) into `image` with its top left corner at (x, y),
// in stb_easy_font's glyphs (about 6 x 7 pixels a character) magnified by
// `scale`, in colour `rgb`; what falls outside the image is cut off.
void drawText(Image& image, int x, int y, const std::string& text, int scale, const uint8_t rgb[3]);

// The images side by side, `columns` per row, with a gap of `gap` pixels in
// `background` colour; every image must have the size of the first.
Image contactSheet(const std::vector<Image>& images, int columns, int gap, const uint8_t background[3]);

}  // namespace csmfrac::render
