#include "render/headless_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>

#include "csmfrac/error.hpp"
#include "render/gl.hpp"

namespace csmfrac::render {

namespace {

[[noreturn]] void fail(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", unsigned(eglGetError()));
  throw Error(ErrorKind::Graphics, std::string("offscreen OpenGL: ") + step + " failed (EGL error " + code +
                                       "); it needs EGL with Mesa (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri, "
                                       "scripts/install-deps.sh installs them)");
}

EGLDisplay openDisplay() {
  // Mesa's surfaceless platform needs no X server, no GPU and no device node.
  auto platformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platformDisplay) {
    EGLDisplay d = platformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  }
  EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return d;
  fail("opening an EGL display");
}

}  // namespace

std::unique_ptr<HeadlessContext> HeadlessContext::create() {
  std::unique_ptr<HeadlessContext> c(new HeadlessContext);
  EGLDisplay display = openDisplay();
  c->m_display = display;
  if (!eglBindAPI(EGL_OPENGL_API)) fail("choosing the desktop OpenGL API");
  const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  eglChooseConfig(display, configAttributes, &config, 1, &configs);
  const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, configs > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                        contextAttributes);
  if (context == EGL_NO_CONTEXT) fail("creating an OpenGL 3.3 core context");
  c->m_context = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) fail("making the context current");
  return c;
}

HeadlessContext::~HeadlessContext() {
  if (m_display) {
    eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (m_context) eglDestroyContext(m_display, m_context);
    eglTerminate(m_display);
  }
}

std::string HeadlessContext::renderer() const {
  const GLubyte* name = glGetString(GL_RENDERER);
  return name ? reinterpret_cast<const char*>(name) : "";
}

}  // namespace csmfrac::render
