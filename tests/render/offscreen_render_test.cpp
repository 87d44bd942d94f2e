// The offscreen renderer draws a known scene: the test reads the pixels.
// Where no EGL context can be made the tests are skipped and say why.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <memory>

#include "csmfrac/error.hpp"
#include "csmfrac/run.hpp"
#include "csmfrac/world.hpp"
#include "render/headless_context.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"
#include "render/renderer.hpp"
#include "render/world_painter.hpp"
#include "test_scenes.hpp"

namespace csmfrac::render {
namespace {

// One context for the whole test program (EGL displays are per process).
HeadlessContext* context(std::string& why) {
  static std::unique_ptr<HeadlessContext> c;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      c = HeadlessContext::create();
    } catch (const Error& e) {
      error = e.what();
    }
  }
  why = error;
  return c.get();
}

#define REQUIRE_GL()                                              \
  do {                                                            \
    std::string why;                                              \
    if (!context(why)) GTEST_SKIP() << why;             \
  } while (0)

struct Counts {
  int background = 0, crack = 0, object = 0, total = 0;
};

// Background: within 2/255 of the clear colour. Crack: orange (red well
// above green above blue). Object: anything else that is not grid grey.
Counts classify(const Image& image) {
  Counts n;
  const int bg[3] = {int(std::lround(kBackground.r * 255)), int(std::lround(kBackground.g * 255)),
                     int(std::lround(kBackground.b * 255))};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.pixel(x, y);
      ++n.total;
      if (std::abs(p[0] - bg[0]) <= 2 && std::abs(p[1] - bg[1]) <= 2 && std::abs(p[2] - bg[2]) <= 2) {
        ++n.background;
      } else if (p[0] > 90 && p[0] > p[1] + 40 && p[1] > p[2] + 10) {
        ++n.crack;
      } else if (p[2] > bg[2] + 25) {  // lit surface: bluish grey, brighter than the grid
        ++n.object;
      }
    }
  return n;
}

Image draw(const World& world, int width, int height) {
  OffscreenTarget target(width, height);
  WorldPainter painter;
  target.bind();
  painter.paint(world, defaultView(world), width, height);
  Image image{width, height, {}};
  target.read(image.rgb);
  return image;
}

World singleTet() {
  Scene scene = loadScene(test::shippedScenePath("single_tet"));
  return makeSceneWorld(scene);
}

TEST(RenderOffscreen, DrawsTheObjectOnTheBackgroundWithoutCracksBeforeFracture) {
  REQUIRE_GL();
  const World world = singleTet();
  const Image image = draw(world, 320, 240);
  ASSERT_EQ(image.rgb.size(), 320u * 240u * 3u);
  const Counts n = classify(image);
  // The top corners are background (the grid lies below the object).
  for (int x : {0, 319}) {
    const uint8_t* p = image.pixel(x, 0);
    EXPECT_NEAR(p[0], kBackground.r * 255, 2.0);
    EXPECT_NEAR(p[1], kBackground.g * 255, 2.0);
    EXPECT_NEAR(p[2], kBackground.b * 255, 2.0);
  }
  EXPECT_EQ(n.crack, 0);
  EXPECT_GT(n.object, n.total / 100);  // the tet covers a plausible area: measured about 5%
  EXPECT_LT(n.object, n.total / 3);
  EXPECT_GT(n.background, n.total / 2);
  // The object is in the middle third across.
  int left = 320, right = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const uint8_t* p = image.pixel(x, y);
      if (p[2] > kBackground.b * 255 + 60) left = std::min(left, x), right = std::max(right, x);
    }
  EXPECT_GT(left, 320 / 5);
  EXPECT_LT(right, 4 * 320 / 5);
}

TEST(RenderOffscreen, CrackFacesShowAfterFracture) {
  REQUIRE_GL();
  World world = singleTet();
  int steps = 0;
  while (world.fractureEvents() == 0 && steps < 200) world.step(), ++steps;
  ASSERT_GE(world.fractureEvents(), 1u);
  for (int i = 0; i < 10; ++i) world.step();  // the pieces part a little
  const Counts n = classify(draw(world, 320, 240));
  EXPECT_GT(n.crack, n.total / 500);  // crack faces in sight
  EXPECT_GT(n.object, n.total / 100);
}

// Labels: text in its colour where it was put, magnified, cut at the edge.
TEST(RenderOffscreen, TextIsDrawnWhereItWasPutAndCutAtTheEdge) {
  Image image{60, 20, std::vector<uint8_t>(60 * 20 * 3, 255)};
  const uint8_t ink[3] = {10, 20, 30};
  drawText(image, 2, 3, "frame 1", 2, ink);
  int inked = 0, minX = 60, minY = 20;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 60; ++x)
      if (image.pixel(x, y)[2] == 30) {
        ++inked;
        minX = std::min(minX, x);
        minY = std::min(minY, y);
      }
  EXPECT_GT(inked, 50);
  EXPECT_GE(minX, 2);
  EXPECT_GE(minY, 3);
  EXPECT_EQ(image.pixel(0, 0)[0], 255);
  drawText(image, 50, 15, "cut off at the edge", 3, ink);  // no write past the image
  EXPECT_EQ(image.rgb.size(), 60u * 20u * 3u);
}

TEST(RenderOffscreen, PngRoundTripAndContactSheet) {
  Image a{4, 3, std::vector<uint8_t>(4 * 3 * 3, 10)}, b = a;
  b.rgb.assign(b.rgb.size(), 200);
  const std::string path = ::testing::TempDir() + "/csmfrac_render_test.png";
  writePng(path, a);
  const Image back = readImage(path);
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, a.rgb);
  const uint8_t gap[3] = {1, 2, 3};
  const Image sheet = contactSheet({a, b, a}, 2, 1, gap);
  EXPECT_EQ(sheet.width, 2 * 4 + 3 * 1);
  EXPECT_EQ(sheet.height, 2 * 3 + 3 * 1);
  EXPECT_EQ(sheet.pixel(0, 0)[2], 3);       // gap
  EXPECT_EQ(sheet.pixel(1, 1)[0], 10);      // first image
  EXPECT_EQ(sheet.pixel(1 + 4 + 1, 1)[0], 200);  // second, right of it
  EXPECT_EQ(sheet.pixel(1, 1 + 3 + 1)[0], 10);   // third, below the first
  EXPECT_EQ(sheet.pixel(1 + 4 + 1, 1 + 3 + 1)[0], 1);  // no fourth: gap colour
  const Image half = shrink(Image{4, 2, {0, 0, 0, 100, 100, 100, 0, 0, 0, 0, 0, 0,
                                         0, 0, 0, 100, 100, 100, 0, 0, 0, 0, 0, 0}}, 2);
  ASSERT_EQ(half.width, 2);
  EXPECT_EQ(half.pixel(0, 0)[0], 50);
  EXPECT_EQ(half.pixel(1, 0)[0], 0);
  EXPECT_THROW(readImage(::testing::TempDir() + "/no_such_image.png"), Error);
}

}  // namespace
}  // namespace csmfrac::render
