#include "render/renderer.hpp"

#include <cmath>
#include <string>

#include "csmfrac/error.hpp"

namespace csmfrac::render {

namespace {

const char* kSurfaceVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
uniform mat4 viewMatrix;
uniform mat4 projection;
out vec3 viewNormal;
out vec3 viewPosition;
out vec3 baseColor;
void main() {
  vec4 p = viewMatrix * vec4(position, 1.0);
  viewPosition = p.xyz;
  viewNormal = mat3(viewMatrix) * normal;
  baseColor = color;
  gl_Position = projection * p;
}
)";

// Two directional lights fixed to the camera (key upper left, fill right),
// ambient, and a little specular; back faces (seen through an open crack)
// are lit as if facing the viewer.
const char* kSurfaceFragment = R"(#version 330 core
in vec3 viewNormal;
in vec3 viewPosition;
in vec3 baseColor;
out vec4 fragColor;
void main() {
  vec3 n = normalize(viewNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 toEye = normalize(-viewPosition);
  vec3 key = normalize(vec3(-0.5, 0.8, 0.6));
  vec3 fill = normalize(vec3(0.7, 0.1, 0.5));
  float diffuse = 0.70 * max(dot(n, key), 0.0) + 0.30 * max(dot(n, fill), 0.0);
  float specular = 0.18 * pow(max(dot(n, normalize(key + toEye)), 0.0), 32.0);
  vec3 c = baseColor * (0.22 + diffuse) + vec3(specular);
  fragColor = vec4(min(c, vec3(1.0)), 1.0);
}
)";

const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 viewMatrix;
uniform mat4 projection;
void main() { gl_Position = projection * viewMatrix * vec4(position, 1.0); }
)";

const char* kLineFragment = R"(#version 330 core
uniform vec3 lineColor;
out vec4 fragColor;
void main() { fragColor = vec4(lineColor, 1.0); }
)";

// Throws with the driver's log when a shader did not compile or a program
// did not link (`deleteObject` frees it first).
template <typename Iv, typename Log, typename Delete>
void checkStatus(GLuint object, GLenum status, Iv getIv, Log getLog, Delete deleteObject, const char* what) {
  GLint ok = 0;
  getIv(object, status, &ok);
  if (ok) return;
  char log[2048] = {};
  getLog(object, GLsizei(sizeof log), nullptr, log);
  deleteObject(object);
  throw Error(ErrorKind::Graphics, std::string(what) + " failed: " + log);
}

GLuint compile(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  checkStatus(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader, "shader compilation");
  return shader;
}

GLuint link(const char* vertex, const char* fragment) {
  GLuint vs = compile(GL_VERTEX_SHADER, vertex), fs = compile(GL_FRAGMENT_SHADER, fragment);
  GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  checkStatus(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram, "shader link");
  return program;
}

void setCamera(GLuint program, const OrbitCamera& camera, float aspect) {
  const Eigen::Matrix4f view = camera.view(), projection = camera.projection(aspect);
  glUniformMatrix4fv(glGetUniformLocation(program, "viewMatrix"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, projection.data());
}

}  // namespace

SurfaceRenderer::SurfaceRenderer() {
  m_surfaceProgram = link(kSurfaceVertex, kSurfaceFragment);
  m_lineProgram = link(kLineVertex, kLineFragment);
  glGenVertexArrays(1, &m_surfaceVao);
  glGenBuffers(1, &m_surfaceVbo);
  glBindVertexArray(m_surfaceVao);
  glBindBuffer(GL_ARRAY_BUFFER, m_surfaceVbo);
  const GLsizei stride = sizeof(DrawVertex);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(DrawVertex, position)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(DrawVertex, normal)));
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(DrawVertex, color)));
  for (GLuint a = 0; a < 3; ++a) glEnableVertexAttribArray(a);
  glGenVertexArrays(1, &m_lineVao);
  glGenBuffers(1, &m_lineVbo);
  glBindVertexArray(m_lineVao);
  glBindBuffer(GL_ARRAY_BUFFER, m_lineVbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
}

SurfaceRenderer::~SurfaceRenderer() {
  glDeleteBuffers(1, &m_surfaceVbo);
  glDeleteBuffers(1, &m_lineVbo);
  glDeleteVertexArrays(1, &m_surfaceVao);
  glDeleteVertexArrays(1, &m_lineVao);
  glDeleteProgram(m_surfaceProgram);
  glDeleteProgram(m_lineProgram);
}

void SurfaceRenderer::upload(GLuint buffer, const void* data, std::size_t bytes, std::size_t& capacity) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  if (bytes > capacity) {
    capacity = bytes + bytes / 2;
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), data);
}

void SurfaceRenderer::draw(const std::vector<DrawVertex>& triangles, const OrbitCamera& camera, int width, int height,
                           const FrameStyle& style, const std::vector<Vec3f>& lines, Rgb lineColor) {
  glViewport(0, 0, width, height);
  glClearColor(kBackground.r, kBackground.g, kBackground.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // an open crack shows the inside of a piece
  const float aspect = float(width) / float(std::max(height, 1));

  auto drawLines = [&](const std::vector<Vec3f>& points, Rgb color) {
    if (points.empty()) return;
    glUseProgram(m_lineProgram);
    setCamera(m_lineProgram, camera, aspect);
    glUniform3f(glGetUniformLocation(m_lineProgram, "lineColor"), color.r, color.g, color.b);
    glBindVertexArray(m_lineVao);
    upload(m_lineVbo, points.data(), points.size() * sizeof(Vec3f), m_lineCapacity);
    glDrawArrays(GL_LINES, 0, GLsizei(points.size()));
  };

  if (style.grid) {
    m_gridLines.clear();
    const int n = int(std::ceil(style.gridExtent / style.gridStep));
    const Vec3f c = camera.target;
    const float x0 = std::round(c.x / style.gridStep) * style.gridStep;
    const float z0 = std::round(c.z / style.gridStep) * style.gridStep;
    for (int i = -n; i <= n; ++i) {
      const float o = float(i) * style.gridStep;
      m_gridLines.push_back({x0 + o, style.groundY, z0 - style.gridExtent});
      m_gridLines.push_back({x0 + o, style.groundY, z0 + style.gridExtent});
      m_gridLines.push_back({x0 - style.gridExtent, style.groundY, z0 + o});
      m_gridLines.push_back({x0 + style.gridExtent, style.groundY, z0 + o});
    }
    drawLines(m_gridLines, kGridColor);
  }

  if (!triangles.empty()) {
    glUseProgram(m_surfaceProgram);
    setCamera(m_surfaceProgram, camera, aspect);
    glBindVertexArray(m_surfaceVao);
    upload(m_surfaceVbo, triangles.data(), triangles.size() * sizeof(DrawVertex), m_surfaceCapacity);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);  // edges drawn over the faces win the depth test
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles.size()));
    glDisable(GL_POLYGON_OFFSET_FILL);
    if (style.wireframe) {
      glUseProgram(m_lineProgram);
      setCamera(m_lineProgram, camera, aspect);
      glUniform3f(glGetUniformLocation(m_lineProgram, "lineColor"), 0.12f, 0.12f, 0.14f);
      glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles.size()));
      glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    }
  }
  if (style.linesOnTop) glDisable(GL_DEPTH_TEST);
  drawLines(lines, lineColor);
  glEnable(GL_DEPTH_TEST);
  glBindVertexArray(0);
}

OffscreenTarget::OffscreenTarget(int width, int height) : m_width(width), m_height(height) {
  glGenFramebuffers(1, &m_msFbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m_msFbo);
  glGenRenderbuffers(1, &m_msColor);
  glBindRenderbuffer(GL_RENDERBUFFER, m_msColor);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_msColor);
  glGenRenderbuffers(1, &m_msDepth);
  glBindRenderbuffer(GL_RENDERBUFFER, m_msDepth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m_msDepth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorKind::Graphics, "offscreen OpenGL: a " + std::to_string(width) + "x" + std::to_string(height) +
                                         " multisampled framebuffer is not supported");
  glGenFramebuffers(1, &m_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
  glGenRenderbuffers(1, &m_color);
  glBindRenderbuffer(GL_RENDERBUFFER, m_color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_color);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error(ErrorKind::Graphics, "offscreen OpenGL: a " + std::to_string(width) + "x" + std::to_string(height) +
                                         " framebuffer is not supported");
}

OffscreenTarget::~OffscreenTarget() {
  glDeleteFramebuffers(1, &m_msFbo);
  glDeleteFramebuffers(1, &m_fbo);
  GLuint buffers[] = {m_msColor, m_msDepth, m_color};
  glDeleteRenderbuffers(3, buffers);
}

void OffscreenTarget::bind() { glBindFramebuffer(GL_FRAMEBUFFER, m_msFbo); }

void OffscreenTarget::read(std::vector<uint8_t>& rgb) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_msFbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m_fbo);
  glBlitFramebuffer(0, 0, m_width, m_height, 0, 0, m_width, m_height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
  readPixelsTopDown(m_width, m_height, rgb);
}

void readPixelsTopDown(int width, int height, std::vector<uint8_t>& rgb) {
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<uint8_t> bottomUp(std::size_t(width) * std::size_t(height) * 3);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
  rgb.resize(bottomUp.size());
  const std::size_t row = std::size_t(width) * 3;
  for (int y = 0; y < height; ++y)
    std::copy_n(bottomUp.data() + std::size_t(height - 1 - y) * row, row, rgb.data() + std::size_t(y) * row);
}

}  // namespace csmfrac::render
