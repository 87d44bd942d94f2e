// An OpenGL 3.3 core context without a window or a display: EGL on Mesa's
// surfaceless platform (its software rasterizer where there is no GPU).
// Drawing goes to framebuffer objects (OffscreenTarget).
#pragma once

#include <memory>
#include <string>

namespace csmfrac::render {

class HeadlessContext {
 public:
  // Makes the context current on this thread. Throws csmfrac::Error
  // (ErrorKind::Graphics) saying which step failed and what to install.
  static std::unique_ptr<HeadlessContext> create();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  HeadlessContext() = default;
  void* m_display = nullptr;
  void* m_context = nullptr;
};

}  // namespace csmfrac::render
