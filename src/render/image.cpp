#include "render/image.hpp"

#include <stb_easy_font.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cstring>

#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"

namespace csmfrac::render {

void writePng(const std::string& path, const Image& image) {
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
    throw Error(ErrorKind::Io, path + ": PNG encoding failed");
  writeFileAtomic(path, bytes);
}

Image readImage(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data) throw Error(ErrorKind::Io, path + ": cannot read image: " + stbi_failure_reason());
  Image image{w, h, std::vector<uint8_t>(data, data + std::size_t(w) * std::size_t(h) * 3)};
  stbi_image_free(data);
  return image;
}

Image shrink(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out{image.width / factor, image.height / factor, {}};
  out.rgb.resize(std::size_t(out.width) * std::size_t(out.height) * 3);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx) sum += image.pixel(x * factor + dx, y * factor + dy)[c];
        out.rgb[(std::size_t(y) * std::size_t(out.width) + std::size_t(x)) * 3 + std::size_t(c)] =
            uint8_t(sum / (factor * factor));
      }
  return out;
}

void drawText(Image& image, int x, int y, const std::string& text, int scale, const uint8_t rgb[3]) {
  // stb_easy_font gives each glyph as axis-aligned quads of 4 vertices
  // (x, y, z floats and 4 colour bytes each), in pixels from the origin.
  std::string printable;
  for (char c : text) printable += (c >= 32 && c < 127) ? c : '?';
  std::vector<char> buffer(printable.size() * 270 + 64);  // stb's bound: about 270 bytes a glyph
  const int quads = stb_easy_font_print(0.0f, 0.0f, printable.data(), nullptr, buffer.data(), int(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    float lo[2] = {1e9f, 1e9f}, hi[2] = {-1e9f, -1e9f};
    for (int v = 0; v < 4; ++v) {
      float p[2];
      std::memcpy(p, buffer.data() + (std::size_t(q) * 4 + std::size_t(v)) * 16, sizeof p);
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
    const int x0 = std::max(0, x + int(lo[0]) * scale), x1 = std::min(image.width, x + int(hi[0]) * scale);
    const int y0 = std::max(0, y + int(lo[1]) * scale), y1 = std::min(image.height, y + int(hi[1]) * scale);
    for (int py = y0; py < y1; ++py)
      for (int px = x0; px < x1; ++px)
        std::copy_n(rgb, 3, image.rgb.data() + (std::size_t(py) * std::size_t(image.width) + std::size_t(px)) * 3);
  }
}

Image contactSheet(const std::vector<Image>& images, int columns, int gap, const uint8_t background[3]) {
  if (images.empty()) return {};
  const int w = images[0].width, h = images[0].height;
  const int count = int(images.size());
  columns = std::max(1, std::min(columns, count));
  const int rows = (count + columns - 1) / columns;
  Image sheet{columns * w + (columns + 1) * gap, rows * h + (rows + 1) * gap, {}};
  sheet.rgb.resize(std::size_t(sheet.width) * std::size_t(sheet.height) * 3);
  for (std::size_t i = 0; i < sheet.rgb.size(); ++i) sheet.rgb[i] = background[i % 3];
  for (int k = 0; k < count; ++k) {
    if (images[std::size_t(k)].width != w || images[std::size_t(k)].height != h)
      throw Error(ErrorKind::Usage, "contactSheet: the images differ in size");
    const int x0 = gap + (k % columns) * (w + gap), y0 = gap + (k / columns) * (h + gap);
    for (int y = 0; y < h; ++y)
      std::copy_n(images[std::size_t(k)].pixel(0, y), std::size_t(w) * 3,
                  sheet.rgb.data() + (std::size_t(y0 + y) * std::size_t(sheet.width) + std::size_t(x0)) * 3);
  }
  return sheet;
}

}  // namespace csmfrac::render
