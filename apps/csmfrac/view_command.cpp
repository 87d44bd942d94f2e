// `csmfrac view SCENE`: the interactive viewer. A GLFW window with an
// OpenGL 3.3 core context draws the world as `csmfrac render` does; a Dear
// ImGui panel plays, pauses, steps and resets it, changes the live
// settings and shows the timings and counts; the mouse orbits, pans, zooms
// and grabs the object to tear it. --frames/--screenshot/--drag/--report
// script it for tests and batch use.
#include "render/gl.hpp"  // before GLFW, which then includes no GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/run.hpp"
#include "render/image.hpp"
#include "render/picking.hpp"
#include "render/world_painter.hpp"

namespace csmfrac::cli {

namespace {

// GLFW's own words for its last error, kept for our one line instead of
// printed: "X11: The DISPLAY environment variable is missing".
std::string g_glfwError;

std::string glfwReason() { return g_glfwError.empty() ? "" : " (GLFW: " + g_glfwError + ")"; }

struct ViewArgs {
  std::string scene;
  std::string size = "1280x800";
  int frames = 0;
  std::string screenshot;
  std::string drag;
  std::string throwAt;  // --throw FRAME:X,Y
  std::string report;
  int threads = 0;
  BackendOptions backend;
  std::vector<std::string> sets;
  std::vector<std::string> show;  // display toggles to start with
  bool paused = false;
};

// --show: the panel's display toggles, by name.
constexpr std::array<const char*, 7> kShowNames = {"wireframe", "tets",    "clusters", "pieces",
                                                   "no-cracks", "no-grid", "no-panel"};
std::string showNames() {
  std::string out;
  for (const char* name : kShowNames) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}
void checkShow(const std::vector<std::string>& show) {
  for (const std::string& s : show)
    if (std::find(kShowNames.begin(), kShowNames.end(), s) == kShowNames.end())
      throw Error(ErrorKind::Usage, "--show: \"" + s + "\" is not one of " + showNames());
}

// "FRAME:X0,Y0->X1,Y1": pressed at (X0, Y0) in window coordinates at that
// frame, moved in a straight line to (X1, Y1) over kDragFrames frames, then
// held until the viewer exits.
struct DragScript {
  int frame = -1;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
constexpr int kDragFrames = 20;

DragScript parseDrag(const std::string& text) {
  DragScript d;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d:%lf,%lf->%lf,%lf%c", &d.frame, &d.x0, &d.y0, &d.x1, &d.y1, &rest) != 5 ||
      d.frame < 0 || !std::isfinite(d.x0 + d.y0 + d.x1 + d.y1))
    throw Error(ErrorKind::Usage, "--drag: \"" + text + "\" is not FRAME:X,Y->X,Y (window pixels, e.g. 10:640,400->800,300)");
  return d;
}

// --throw: at frame `frame`, T pressed with the mouse at (x, y).
struct ThrowScript {
  int frame = -1;
  double x = 0, y = 0;
};

ThrowScript parseThrow(const std::string& text) {
  ThrowScript t;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d:%lf,%lf%c", &t.frame, &t.x, &t.y, &rest) != 3 || t.frame < 0 ||
      !std::isfinite(t.x + t.y))
    throw Error(ErrorKind::Usage, "--throw: \"" + text + "\" is not FRAME:X,Y (window pixels, e.g. 10:640,400)");
  return t;
}

nlohmann::json vec(const Vec3f& v) { return {v.x, v.y, v.z}; }

class Viewer {
 public:
  Viewer(const ViewArgs& args, int width, int height) : m_args(args) {
    if (!args.drag.empty()) m_script = parseDrag(args.drag);
    if (!args.throwAt.empty()) m_throwScript = parseThrow(args.throwAt);
    // The scene first: a bad scene fails before a window opens.
    std::vector<std::string> overrides = args.sets;
    if (args.threads > 0) overrides.push_back("solver.threads=" + std::to_string(args.threads));
    appendBackendOverrides(args.backend, overrides);
    m_scene = loadScene(args.scene, overrides);
    m_world = std::make_unique<World>(makeSceneWorld(m_scene));
    for (const std::string& warning : firstStepWarnings(m_scene, *m_world))
      std::fprintf(stderr, "csmfrac: warning: %s\n", oneLine(m_scene.path + ": " + warning).c_str());

    glfwSetErrorCallback([](int, const char* message) { g_glfwError = message ? message : ""; });
    if (!glfwInit())
      throw Error(ErrorKind::Graphics, "view: cannot open a window" + glfwReason() +
                                           "; on a machine without a display use `csmfrac render`, or run the "
                                           "viewer under xvfb-run");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_SAMPLES, 4);
    m_window = glfwCreateWindow(width, height, ("csmfrac: " + m_scene.name).c_str(), nullptr, nullptr);
    if (!m_window) {
      glfwTerminate();
      throw Error(ErrorKind::Graphics, "view: cannot create a window with an OpenGL 3.3 core context" + glfwReason());
    }
    glfwMakeContextCurrent(m_window);
    glfwSwapInterval(args.frames > 0 ? 0 : 1);  // scripted runs do not wait for the display
    glfwSetWindowUserPointer(m_window, this);
    // Our callbacks first: ImGui's, installed next, call them after its own.
    glfwSetScrollCallback(m_window, [](GLFWwindow* w, double, double dy) {
      auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
      if (ImGui::GetIO().WantCaptureMouse) return;
      float& d = self->m_view.camera.distance;
      d = std::clamp(d * float(std::pow(0.9, dy)), 0.02f * self->m_startDistance, 50.0f * self->m_startDistance);
    });
    glfwSetKeyCallback(m_window, [](GLFWwindow* w, int key, int, int action, int) {
      auto* self = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
      if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
      if (key == GLFW_KEY_SPACE) self->m_playing = !self->m_playing;
      if (key == GLFW_KEY_S) self->m_stepOnce = true;
      if (key == GLFW_KEY_R) self->reset();
      if (key == GLFW_KEY_W) self->m_view.frame.wireframe = !self->m_view.frame.wireframe;
      if (key == GLFW_KEY_H) self->m_showPanel = !self->m_showPanel;
      if (key == GLFW_KEY_T) self->throwBall(w);  // through the mouse
      if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(w, GLFW_TRUE);
    });
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(m_window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    m_painter = std::make_unique<render::WorldPainter>();
    m_view = render::defaultView(*m_world, 0.0f);
    m_startDistance = m_view.camera.distance;
    m_live = m_world->liveSettings();
    std::snprintf(m_scenePath, sizeof m_scenePath, "%s", args.scene.c_str());
    for (const std::string& s : args.show) {
      if (s == "wireframe") m_view.frame.wireframe = true;
      if (s == "tets") m_showTets = true;
      if (s == "clusters") m_showClusters = true;
      if (s == "pieces") m_view.surface.pieceColors = true;
      if (s == "no-cracks") m_view.surface.cracks = false;
      if (s == "no-grid") m_view.frame.grid = false;
      if (s == "no-panel") m_showPanel = false;
    }
    m_playing = !args.paused;
  }

  ~Viewer() {
    m_painter.reset();
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(m_window);
    glfwTerminate();
  }

  int run() {
    auto last = std::chrono::steady_clock::now();
    while (!glfwWindowShouldClose(m_window) && !interruptRequested()) {
      glfwPollEvents();
      int w = 0, h = 0, fbw = 0, fbh = 0;
      glfwGetWindowSize(m_window, &w, &h);
      glfwGetFramebufferSize(m_window, &fbw, &fbh);
      if (m_script.frame >= 0) scriptedMouse(w, h);
      else mouse(w, h);
      if (m_throwScript.frame == m_frame) throwBallAt(m_throwScript.x, m_throwScript.y, w, h);
      advance();

      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      m_view.frame.linesOnTop = m_showTets;  // the inner tets show through the surface
      // The object in the middle of what the panel leaves free (the panel
      // is at the right edge; its width is the last frame's).
      const float covered = m_showPanel && w > 0 ? std::min(0.6f, m_panelWidth / float(w)) : 0.0f;
      m_view.camera.centerX = -covered;
      m_painter->paint(*m_world, m_view, fbw, fbh, overlayLines(),
                       m_showTets ? render::Rgb{0.55f, 0.55f, 0.30f} : render::Rgb{0.85f, 0.85f, 0.35f});
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      if (m_showPanel) panel();
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      const auto now = std::chrono::steady_clock::now();
      const double seconds = std::chrono::duration<double>(now - last).count();
      last = now;
      m_fps = m_fps == 0.0 ? 1.0 / std::max(seconds, 1e-6) : 0.9 * m_fps + 0.1 / std::max(seconds, 1e-6);
      ++m_frame;
      if (m_args.frames > 0 && m_frame >= m_args.frames) {
        if (!m_args.screenshot.empty()) {
          try {
            screenshot(fbw, fbh);
          } catch (const Error&) {
            if (!m_args.report.empty()) report();  // what happened is still written
            throw;
          }
        }
        break;
      }
      glfwSwapBuffers(m_window);
    }
    if (!m_args.report.empty()) report();
    return interruptRequested() ? kInterruptedStatus : 0;  // main then ends by the signal
  }

 private:
  // T: a ball from the eye through the mouse, a collider moving at twice
  // the framing distance per second for five seconds (it hits, pushes and
  // breaks what is in its way; docs/viewer.md).
  void throwBall(GLFWwindow* window) {
    int w = 0, h = 0;
    double x = 0.0, y = 0.0;
    glfwGetWindowSize(window, &w, &h);
    glfwGetCursorPos(window, &x, &y);
    throwBallAt(x, y, w, h);
  }

  void throwBallAt(double x, double y, int w, int h) {
    ++m_thrown;
    const render::Ray ray = render::pixelRay(m_view.camera, x, y, std::max(w, 1), std::max(h, 1));
    ColliderSpec ball;
    ball.name = "thrown" + std::to_string(m_world->settings().colliders.size());
    ball.shape = ColliderSpec::Shape::Sphere;
    ball.radius = 0.05 * m_startDistance;
    ball.center = ray.origin.cast<double>();
    ball.restitution = 0.3;
    const double t = m_world->time(), speed = 2.0 * m_startDistance, seconds = 5.0;
    ball.keyframes = {{t, {}, 0.0}, {t + seconds, ray.direction.cast<double>() * (speed * seconds), 0.0}};
    m_world->addCollider(ball);
    render::showColliders(m_view, m_world->settings().colliders);
  }

  void reset() {
    endGrab();
    m_grabMain = kInvalidIndex;  // the report names no vertex of a world that is gone
    m_grabVertices.clear();
    m_world = std::make_unique<World>(makeSceneWorld(m_scene));
    m_world->setLiveSettings(m_live);
    m_stepDebt = 0.0;
  }

  void load(const std::string& path) {
    try {
      Scene scene = loadScene(path, {});
      auto world = std::make_unique<World>(makeSceneWorld(scene));
      endGrab();
      m_grabMain = kInvalidIndex;
      m_grabVertices.clear();
      m_scene = std::move(scene);
      m_world = std::move(world);
      m_view = render::defaultView(*m_world, 0.0f);
      m_startDistance = m_view.camera.distance;
      m_live = m_world->liveSettings();
      m_loadError.clear();
      glfwSetWindowTitle(m_window, ("csmfrac: " + m_scene.name).c_str());
    } catch (const Error& e) {
      m_loadError = e.what();  // the current scene stays
    }
  }

  void advance() {
    int frames = 0;
    if (m_playing) {
      m_stepDebt += m_timeScale;
      frames = int(std::min(m_stepDebt, 8.0));
      m_stepDebt -= std::floor(m_stepDebt);
    } else if (m_stepOnce) {
      frames = 1;
    }
    m_stepOnce = false;
    for (int f = 0; f < frames; ++f) {
      m_world->stepFrame();
      // The grab keeps its order through compactions, however many the frame had.
      if (m_grabbing && m_world->compactions() != m_grabCompactions) followCompaction();
    }
  }

  // ---- the mouse: left on the object grabs, left elsewhere orbits, right pans, wheel zooms
  void mouse(int w, int h) {
    double x = 0, y = 0;
    glfwGetCursorPos(m_window, &x, &y);
    const bool left = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool right = glfwGetMouseButton(m_window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    pointer(x, y, left, right, ImGui::GetIO().WantCaptureMouse, w, h);
  }

  // One frame of the pointer: the real mouse, or a replayed drag.
  void pointer(double x, double y, bool left, bool right, bool overPanel, int w, int h) {
    if (m_mode == Mode::None && !overPanel) {
      if (left) m_mode = beginGrab(x, y, w, h) ? Mode::Grab : Mode::Orbit;
      else if (right) m_mode = Mode::Pan;
    } else if (m_mode != Mode::None) {
      const float dx = float(x - m_lastX), dy = float(y - m_lastY);
      if (m_mode == Mode::Orbit) {
        m_view.camera.azimuth -= 0.3f * dx;
        m_view.camera.elevation = std::clamp(m_view.camera.elevation + 0.3f * dy, -89.0f, 89.0f);
      } else if (m_mode == Mode::Pan) {
        const Eigen::Matrix4f v = m_view.camera.view();
        const float scale = m_view.camera.distance * 0.0015f;
        const Vec3f rightAxis{v(0, 0), v(0, 1), v(0, 2)}, upAxis{v(1, 0), v(1, 1), v(1, 2)};
        m_view.camera.target += (rightAxis * (-dx) + upAxis * dy) * scale;
      } else if (m_mode == Mode::Grab) {
        moveGrab(x, y, w, h);
      }
      if ((m_mode == Mode::Pan && !right) || (m_mode != Mode::Pan && !left)) {
        if (m_mode == Mode::Grab) endGrab();
        m_mode = Mode::None;
      }
    }
    m_lastX = x;
    m_lastY = y;
  }

  // The replayed drag goes through the same pointer logic as the mouse:
  // pressed on the object it grabs, elsewhere it orbits (the panel is not
  // in its way).
  void scriptedMouse(int w, int h) {
    const DragScript& d = m_script;
    if (m_frame < d.frame) return;
    const double t = std::min(1.0, double(m_frame - d.frame) / kDragFrames);
    pointer(d.x0 + t * (d.x1 - d.x0), d.y0 + t * (d.y1 - d.y0), true, false, false, w, h);
  }

  // The vertices of the hit piece within a small radius of the hit point.
  bool beginGrab(double x, double y, int w, int h) {
    const render::Ray ray = render::pixelRay(m_view.camera, x, y, w, h);
    const std::span<const Vec3f> pos = m_world->positions();
    const BoundarySurface& surface = m_world->surface();
    const auto hit = render::pickSurface(ray, pos, surface);
    if (!hit) return false;
    const Tri& t = surface.triangles[hit->triangle];
    uint32_t nearest = t[0];
    for (uint32_t v : t)
      if (squaredNorm(pos[v] - hit->point) < squaredNorm(pos[nearest] - hit->point)) nearest = v;
    const std::span<const uint32_t> piece = m_world->vertexPieces();
    const float radius = 0.06f * m_view.frame.gridExtent;  // 12% of the rest shape's largest extent
    m_grabVertices.clear();
    m_grabStart.clear();
    for (uint32_t v = 0; v < pos.size(); ++v) {
      if (!m_world->mesh().vertexValid[v] || piece[v] != piece[nearest]) continue;
      if (v == nearest || squaredNorm(pos[v] - hit->point) < radius * radius) {
        m_grabVertices.push_back(v);
        m_grabStart.push_back(pos[v]);
      }
    }
    m_grabMain = nearest;
    m_grabMainStart = pos[nearest];
    m_grabPoint = hit->point;
    const Vec3f eye = m_view.camera.eye();
    m_grabNormal = normalized(m_view.camera.target - eye);
    m_grabPixelStart = {x, y};
    m_grabCompactions = m_world->compactions();
    m_grabbing = true;
    m_world->grab(m_grabVertices, m_grabStart);
    m_lastTarget = m_grabMainStart;
    return true;
  }

  void moveGrab(double x, double y, int w, int h) {
    if (!m_grabbing) return;
    const auto p = render::rayPlane(render::pixelRay(m_view.camera, x, y, w, h), m_grabPoint, m_grabNormal);
    if (!p) return;
    const Vec3f delta = *p - m_grabPoint;
    m_targets.resize(m_grabStart.size());
    for (std::size_t i = 0; i < m_grabStart.size(); ++i) m_targets[i] = m_grabStart[i] + delta;
    m_world->grab(m_grabVertices, m_targets);
    m_lastTarget = m_grabMainStart + delta;
  }

  // A compaction renumbered the mesh: the world renumbered the grab (in
  // order, dropping removed vertices); take its ids, or let go when some
  // grabbed vertex was removed.
  void followCompaction() {
    m_grabCompactions = m_world->compactions();
    const std::span<const uint32_t> now = m_world->grabbedVertices();
    if (now.size() != m_grabVertices.size()) {
      endGrab();
      m_grabMain = kInvalidIndex;
      return;
    }
    for (std::size_t i = 0; i < now.size(); ++i)
      if (m_grabVertices[i] == m_grabMain) m_grabMain = now[i];
    m_grabVertices.assign(now.begin(), now.end());
  }

  void endGrab() {
    if (!m_grabbing) return;
    m_world->releaseGrab();
    m_grabbing = false;
  }

  // Tet edges or cluster links, as asked in the panel.
  const std::vector<Vec3f>& overlayLines() {
    m_lines.clear();
    const std::span<const Vec3f> pos = m_world->positions();
    if (m_showTets) {
      const TetMesh& mesh = m_world->mesh();
      for (uint32_t t = 0; t < mesh.tetCount(); ++t) {
        if (!mesh.tetValid[t]) continue;
        const Tet& k = mesh.tets[t];
        for (int a = 0; a < 4; ++a)
          for (int b = a + 1; b < 4; ++b) m_lines.push_back(pos[k[a]]), m_lines.push_back(pos[k[b]]);
      }
    }
    if (m_showClusters) {  // each cluster: its current centroid to every member
      const ClusterView clusters = m_world->clusters();
      for (uint32_t c = 0; c < clusters.size(); ++c) {
        if (!clusters.valid(c)) continue;
        for (uint32_t v : clusters.members(c)) m_lines.push_back(clusters.centroid(c)), m_lines.push_back(pos[v]);
      }
    }
    return m_lines;
  }

  void panel() {
    // At the right edge; on a small window it starts folded (click its title).
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(display.x - 10.0f, 10.0f), ImGuiCond_FirstUseEver, ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowCollapsed(display.x < 1000.0f, ImGuiCond_FirstUseEver);
    ImGui::Begin("csmfrac", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    m_panelWidth = ImGui::IsWindowCollapsed() ? 0.0f : ImGui::GetWindowSize().x + 20.0f;  // and its margins
    ImGui::PushItemWidth(150.0f);
    ImGui::Text("%s   t = %.2f s   step %llu", m_scene.name.c_str(), m_world->time(),
                static_cast<unsigned long long>(m_world->stepCount()));
    if (ImGui::Button(m_playing ? "Pause" : "Play")) m_playing = !m_playing;
    ImGui::SameLine();
    if (ImGui::Button("Step")) m_stepOnce = true;
    ImGui::SameLine();
    if (ImGui::Button("Reset")) reset();
    ImGui::SliderFloat("time scale", &m_timeScale, 0.1f, 4.0f, "%.2f");

    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::Checkbox("wireframe", &m_view.frame.wireframe);
      ImGui::SameLine();
      ImGui::Checkbox("tets", &m_showTets);
      ImGui::SameLine();
      ImGui::Checkbox("clusters", &m_showClusters);
      ImGui::Checkbox("crack faces", &m_view.surface.cracks);
      ImGui::SameLine();
      ImGui::Checkbox("piece colours", &m_view.surface.pieceColors);
      ImGui::SameLine();
      ImGui::Checkbox("grid", &m_view.frame.grid);
    }
    if (ImGui::CollapsingHeader("Simulation", ImGuiTreeNodeFlags_DefaultOpen)) {
      // Typed values (ctrl+click) are clamped to the sliders' ranges too.
      constexpr ImGuiSliderFlags clamp = ImGuiSliderFlags_AlwaysClamp;
      LiveSettings live = m_live;
      float alpha = float(live.alpha), threshold = float(live.threshold);
      const bool alphaMoved = ImGui::SliderFloat("alpha", &alpha, 0.01f, 1.0f, "%.2f", clamp);
      bool changed = alphaMoved;
      changed |= ImGui::SliderInt("iterations", &live.iterations, 1, 200, "%d", clamp);
      changed |= ImGui::Checkbox("fracture", &live.fracture);
      const bool thresholdMoved = ImGui::SliderFloat("threshold", &threshold, 1.01f, 3.0f, "%.2f", clamp);
      changed |= thresholdMoved;
      int sweep = int(live.sweep), mode = int(live.mode);
      changed |= ImGui::Combo("sweep", &sweep, "gauss_seidel\0jacobi\0gauss_seidel_colored\0");
      changed |= ImGui::Combo("fracture mode", &mode, "thesis\0multi\0");
      changed |= ImGui::SliderInt("threads", &live.threads, 1, 16, "%d", clamp);
      if (changed) {
        if (alphaMoved) live.alpha = alpha;  // untouched values keep the scene's exact doubles
        if (thresholdMoved) live.threshold = threshold;
        live.sweep = SweepType(sweep);
        live.mode = FractureMode(mode);
        try {
          m_world->setLiveSettings(live);
          m_live = live;
          m_settingsError.clear();
        } catch (const Error& e) {
          m_settingsError = e.what();
        }
      }
      if (!m_settingsError.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", m_settingsError.c_str());
    }
    if (ImGui::CollapsingHeader("Statistics", ImGuiTreeNodeFlags_DefaultOpen)) {
      ImGui::Text("%.1f fps", m_fps);
      // The last frame's stages, and the parts of its fracture stage indented below it.
      const StepProfile& profile = m_world->lastFrameProfile();
      for (std::size_t i = 0; i < StepProfile::kStageCount; ++i)
        ImGui::Text("%-12s %8.3f ms", World::stageNames()[i], profile.stageMs[i]);
      for (std::size_t i = 0; i < StepProfile::kFracturePartCount; ++i)
        ImGui::Text("  %-10s %8.3f ms", World::fracturePartNames()[i], profile.fractureMs[i]);
      const TetMesh& mesh = m_world->mesh();
      ImGui::Text("%zu vertices, %zu tets, %zu clusters", mesh.validVertexCount(), mesh.validTetCount(),
                  m_world->validClusterCount());
      ImGui::Text("%u pieces, %llu fracture events", m_world->pieceCount(),
                  static_cast<unsigned long long>(m_world->fractureEvents()));
    }
    if (ImGui::CollapsingHeader("Scene")) {
      ImGui::InputText("file", m_scenePath, sizeof m_scenePath);
      if (ImGui::Button("Load")) load(m_scenePath);
      if (!m_loadError.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", m_loadError.c_str());
    }
    ImGui::TextDisabled("left: grab / orbit   right: pan   wheel: zoom");
    ImGui::TextDisabled("space: play/pause   S: step   R: reset   W: wireframe   H: hide");
    ImGui::PopItemWidth();
    ImGui::End();
  }

  void screenshot(int w, int h) {
    render::Image image{w, h, {}};
    glReadBuffer(GL_BACK);
    render::readPixelsTopDown(w, h, image.rgb);
    render::writePng(m_args.screenshot, image);
  }

  // What the run did, for scripts and tests: the grabbed vertex is checked
  // through the world's state, not only through the picture.
  void report() {
    int w = 0, h = 0;
    glfwGetWindowSize(m_window, &w, &h);
    nlohmann::json j;
    j["scene"] = m_scene.name;
    j["frames"] = m_frame;
    j["steps"] = m_world->stepCount();
    j["fracture_events"] = m_world->fractureEvents();
    j["pieces"] = m_world->pieceCount();
    j["thrown"] = m_thrown;
    Vec3d centre{};  // of mass, of the valid vertices
    double mass = 0.0;
    for (std::size_t v = 0; v < m_world->mesh().vertexCount(); ++v)
      if (m_world->mesh().vertexValid[v]) {
        centre += m_world->positions()[v].cast<double>() * double(m_world->mesh().mass[v]);
        mass += m_world->mesh().mass[v];
      }
    if (mass > 0.0) centre = centre / mass;
    j["center_of_mass"] = {centre.x, centre.y, centre.z};
    j["window"] = {w, h};
    j["camera"] = {{"azimuth", m_view.camera.azimuth},
                   {"elevation", m_view.camera.elevation},
                   {"distance", m_view.camera.distance}};
    if (m_grabMain != kInvalidIndex && m_grabMain < m_world->positions().size()) {
      const Vec3f now = m_world->positions()[m_grabMain];
      nlohmann::json g;
      g["vertex"] = m_grabMain;
      g["vertices"] = m_grabVertices.size();
      g["start"] = vec(m_grabMainStart);
      g["end"] = vec(now);
      g["target"] = vec(m_lastTarget);
      g["mouse_start"] = {m_grabPixelStart.first, m_grabPixelStart.second};  // where the button went down
      if (auto px = render::projectToPixel(m_view.camera, m_grabMainStart, w, h)) g["start_pixel"] = {px->first, px->second};
      if (auto px = render::projectToPixel(m_view.camera, now, w, h)) g["end_pixel"] = {px->first, px->second};
      j["grab"] = g;
    } else {
      j["grab"] = nullptr;
    }
    writeFileAtomic(m_args.report, j.dump(2) + "\n");
  }

  enum class Mode { None, Orbit, Pan, Grab };

  ViewArgs m_args;
  DragScript m_script;
  Scene m_scene;
  std::unique_ptr<World> m_world;
  GLFWwindow* m_window = nullptr;
  std::unique_ptr<render::WorldPainter> m_painter;
  render::WorldView m_view;
  LiveSettings m_live;
  bool m_playing = true, m_stepOnce = false, m_showTets = false, m_showClusters = false, m_showPanel = true;
  float m_panelWidth = 0.0f;  // screen pixels the panel covers at the right, with its margins
  float m_timeScale = 1.0f;
  double m_stepDebt = 0.0, m_fps = 0.0;
  int m_frame = 0;
  int m_thrown = 0;  // balls thrown (T, --throw)
  ThrowScript m_throwScript;
  Mode m_mode = Mode::None;
  double m_lastX = 0, m_lastY = 0;
  bool m_grabbing = false;
  std::vector<uint32_t> m_grabVertices;
  std::vector<Vec3f> m_grabStart, m_targets, m_lines;
  uint32_t m_grabMain = kInvalidIndex;
  Vec3f m_grabMainStart{}, m_grabPoint{}, m_grabNormal{}, m_lastTarget{};
  std::pair<double, double> m_grabPixelStart{0, 0};
  uint64_t m_grabCompactions = 0;
  char m_scenePath[1024] = {};
  std::string m_loadError, m_settingsError;
  float m_startDistance = 1.0f;
};

int viewMain(const ViewArgs& args) {
  int width = 0, height = 0;
  parseSizeOption(args.size, 64, "1280x800", width, height);
  if (!args.drag.empty()) (void)parseDrag(args.drag);  // refused before anything opens
  if (!args.throwAt.empty()) (void)parseThrow(args.throwAt);
  checkShow(args.show);
  // Where the files go must exist before the window opens and the run starts.
  for (const auto& [option, path] : {std::pair<const char*, std::string>{"--screenshot", args.screenshot},
                                     std::pair<const char*, std::string>{"--report", args.report}}) {
    if (path.empty()) continue;
    const std::filesystem::path parent = std::filesystem::absolute(path).parent_path();
    if (!std::filesystem::is_directory(parent))
      throw Error(ErrorKind::Io, std::string(option) + ": " + path + ": the folder " + parent.string() +
                                     " does not exist");
  }
  if (!args.screenshot.empty() && args.frames == 0)
    throw Error(ErrorKind::Usage, "--screenshot needs --frames N (the frame after which the window is written)");
  Viewer viewer(args, width, height);
  return viewer.run();
}

}  // namespace

void addViewCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand("view", "Interactive viewer: play, pause, tear the object with the mouse");
  cmd->add_option("scene", args->scene, "Scene file (JSON, see docs/scenes.md)")->required();
  cmd->add_option("--size", args->size, "Window size WIDTHxHEIGHT (default 1280x800)");
  cmd->add_option("--frames", args->frames, "Draw this many frames, then exit (with --screenshot, --report)")
      ->check(CLI::Range(1, 10000000));
  cmd->add_option("--screenshot", args->screenshot, "After the last frame (--frames), write the window to this PNG");
  cmd->add_option("--drag", args->drag,
                  "FRAME:X,Y->X,Y: replay a left-button drag in window pixels (moved over 20 frames, then held)");
  cmd->add_option("--throw", args->throwAt,
                  "FRAME:X,Y: at that frame, throw a ball through window pixel (X, Y), as T does with the mouse there");
  cmd->add_option("--report", args->report, "On exit, write a JSON report (counts, the grabbed vertex's motion)");
  cmd->add_option("--threads", args->threads, "Worker threads (overrides solver.threads)")->check(CLI::Range(1, 256));
  addBackendOptions(*cmd, args->backend);
  cmd->add_option("--set", args->sets, "Override a scene value: key.path=value (repeatable)");
  cmd->add_option("--show", args->show, "Display toggles to start with, comma-separated: " + showNames())->delimiter(',');
  cmd->add_flag("--paused", args->paused, "Start paused (space or the panel plays)");
  cmd->callback([args, &action] { action = [args] { return viewMain(*args); }; });
}

}  // namespace csmfrac::cli
