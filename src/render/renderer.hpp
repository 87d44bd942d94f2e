// Draws a frame: the boundary surface lit by two lights (a key light from
// the upper left of the camera and a weaker fill from the right), and a
// ground grid under the object. Needs a current OpenGL 3.3 core context;
// draws into whatever framebuffer is bound.
#pragma once

#include <vector>

#include "render/camera.hpp"
#include "render/gl.hpp"
#include "render/surface_vertices.hpp"

namespace csmfrac::render {

struct FrameStyle {
  bool wireframe = false;  // triangle edges drawn over the faces
  bool grid = true;
  float groundY = 0.0f;    // height of the ground grid
  float gridExtent = 2.0f; // half width of the grid
  float gridStep = 0.1f;
  bool linesOnTop = false; // the extra lines drawn through the surface (x-ray), e.g. all tet edges
};

class SurfaceRenderer {
 public:
  SurfaceRenderer();  // compiles the shaders; throws csmfrac::Error (Graphics) with the compiler's log
  ~SurfaceRenderer();
  SurfaceRenderer(const SurfaceRenderer&) = delete;
  SurfaceRenderer& operator=(const SurfaceRenderer&) = delete;

  // Clears to the background and draws. `lines` (pairs of points, e.g. tet
  // edges or cluster links) are drawn in `lineColor` when not empty.
  void draw(const std::vector<DrawVertex>& triangles, const OrbitCamera& camera, int width, int height,
            const FrameStyle& style, const std::vector<Vec3f>& lines = {}, Rgb lineColor = {0.1f, 0.1f, 0.1f});

 private:
  void upload(GLuint buffer, const void* data, std::size_t bytes, std::size_t& capacity);
  GLuint m_surfaceProgram = 0, m_lineProgram = 0;
  GLuint m_surfaceVao = 0, m_surfaceVbo = 0, m_lineVao = 0, m_lineVbo = 0;
  std::size_t m_surfaceCapacity = 0, m_lineCapacity = 0;
  std::vector<Vec3f> m_gridLines;
};

// The bound read framebuffer's pixels [0, width) x [0, height) as RGB, top
// row first (the offscreen target after its resolve, the viewer's back buffer).
void readPixelsTopDown(int width, int height, std::vector<uint8_t>& rgb);

// A framebuffer to draw into off screen (4x multisampled), read back as RGB.
class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  void bind();
  // Top row first, 3 bytes per pixel.
  void read(std::vector<uint8_t>& rgb);
  int width() const { return m_width; }
  int height() const { return m_height; }

 private:
  int m_width, m_height;
  GLuint m_msFbo = 0, m_msColor = 0, m_msDepth = 0, m_fbo = 0, m_color = 0;
};

}  // namespace csmfrac::render
