// `csmfrac render SCENE` simulates a scene and draws it off screen (EGL, no
// display needed); `csmfrac render --from RUN_DIR` draws a run already
// simulated, from its surface OBJs. Either writes one PNG per drawn frame,
// contact_sheet.png (a grid of a few of them, each labelled with its frame
// and time), and render.mp4 when ffmpeg is installed. The camera follows
// the pieces.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"
#include "csmfrac/run.hpp"
#include "progress_bar.hpp"
#include "render/headless_context.hpp"
#include "render/image.hpp"
#include "render/palette.hpp"
#include "render/renderer.hpp"
#include "render/world_painter.hpp"

namespace fs = std::filesystem;

namespace csmfrac::cli {

namespace {

struct RenderArgs {
  std::string scene;
  std::string from;  // a run folder to draw instead of a scene
  std::string out;
  std::string size = "800x600";
  int every = 5;
  std::string camera;
  int frames = 0;
  int threads = 0;
  BackendOptions backend;
  std::vector<std::string> sets;
  bool pieces = false;
  bool wireframe = false;
  bool noVideo = false;
  bool quiet = false;
};

// "AZ,EL" or "AZ,EL,DIST": degrees about the vertical, degrees above the
// horizontal, distance from the object's centre in scene units.
struct CameraChoice {
  float azimuth = 0, elevation = 0, distance = 0;  // distance 0: framed
};

CameraChoice parseCamera(const std::string& text) {
  double az = 0, el = 0, dist = 0;
  int used = -1;
  bool ok = false;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%n", &az, &el, &dist, &used) == 3 && used == int(text.size())) {
    ok = std::isfinite(dist) && dist > 0.0;
  } else if (used = -1; std::sscanf(text.c_str(), "%lf,%lf%n", &az, &el, &used) == 2 && used == int(text.size())) {
    ok = true;
    dist = 0.0;
  }
  ok = ok && std::isfinite(az) && std::isfinite(el) && el >= -89.0 && el <= 89.0;
  if (!ok)
    throw Error(ErrorKind::Usage, "--camera: \"" + text +
                                      "\" is not AZ,EL[,DIST] (degrees, elevation in [-89, 89], distance > 0)");
  return {float(az), float(el), float(dist)};
}

std::string quoted(const std::string& s) {  // for the shell
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// frame_00042.png: five digits, more when the scene has more frames, so
// that the names sort in frame order (ffmpeg takes them in that order).
std::string frameFile(int frame, int frames) {
  const int digits = std::max(5, int(std::to_string(frames).size()));
  char name[48];
  std::snprintf(name, sizeof name, "frame_%0*d.png", digits, frame);
  return name;
}

// Removes an earlier render's frames and video from `outDir` (creating it
// if need be), so the folder shows this render only.
void clearOldRender(const fs::path& outDir) {
  std::error_code ec;
  fs::create_directories(outDir, ec);
  if (ec) throw Error(ErrorKind::Io, outDir.string() + ": cannot create directory: " + ec.message());
  for (const fs::directory_entry& entry : fs::directory_iterator(outDir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() &&
        ((name.rfind("frame_", 0) == 0 && entry.path().extension() == ".png") || name == "render.mp4" ||
         name == "contact_sheet.png"))
      fs::remove(entry.path(), ec);
  }
}

// Frames drawn: every `every`th of `available` (a scene's frames 0, 1, 2,
// ..., so 0, N, 2N; a run's written frames, whatever its output.every),
// and the last. The contact sheet shows up to 12 of them, evenly spaced.
struct FramePlan {
  std::vector<int> drawn, sheet;
};

FramePlan planFrames(const std::vector<int>& available, int every) {
  FramePlan plan;
  for (std::size_t i = 0; i < available.size(); ++i)
    if (i % std::size_t(every) == 0 || i + 1 == available.size()) plan.drawn.push_back(available[i]);
  const int sheetCount = int(std::min<std::size_t>(12, plan.drawn.size()));
  for (int k = 0; k < sheetCount; ++k)
    plan.sheet.push_back(
        plan.drawn[sheetCount == 1 ? 0 : std::size_t(k) * (plan.drawn.size() - 1) / std::size_t(sheetCount - 1)]);
  return plan;
}

// Draws frames into PNGs and keeps the contact sheet's tiles, labelled
// with their frame and time.
class FrameDrawer {
 public:
  FrameDrawer(const RenderArgs& args, int width, int height, fs::path outDir, FramePlan plan, int frames)
      : m_args(args), m_width(width), m_height(height), m_outDir(std::move(outDir)), m_plan(std::move(plan)),
        m_frames(frames), m_context(render::HeadlessContext::create()), m_target(width, height),
        m_image{width, height, {}} {
    if (!args.camera.empty()) m_camera = parseCamera(args.camera);
  }

  std::string renderer() const { return m_context->renderer(); }
  int written() const { return m_written; }
  bool wanted(int frame) const {
    return std::find(m_plan.drawn.begin(), m_plan.drawn.end(), frame) != m_plan.drawn.end();
  }

  // The camera, from the rest shape, before the first frame.
  void setRest(std::span<const Vec3f> rest, const std::vector<ColliderSpec>& colliders = {}) {
    m_view = render::defaultView(rest, 0.0f);
    render::showColliders(m_view, colliders);
    m_restDistance = m_view.camera.distance;
    if (!m_args.camera.empty()) {
      m_view.camera.azimuth = m_camera.azimuth;
      m_view.camera.elevation = m_camera.elevation;
      if (m_camera.distance > 0.0f) m_view.camera.distance = m_camera.distance;
    }
    m_view.surface.pieceColors = m_args.pieces;
    m_view.frame.wireframe = m_args.wireframe;
  }

  void draw(std::span<const Vec3f> positions, const BoundarySurface& surface, int frame, double seconds) {
    if (m_written == 0) clearOldRender(m_outDir);
    // The camera follows the pieces, unless --camera fixed its distance.
    if (m_camera.distance > 0.0f) m_view.camera.distance = m_camera.distance;
    else render::followPieces(m_view, m_restDistance, positions, surface);
    m_target.bind();
    if (seconds >= 0.0) m_view.time = seconds;
    m_painter.paint(positions, surface, m_view, m_width, m_height);
    m_target.read(m_image.rgb);
    render::writePng((m_outDir / frameFile(frame, m_frames)).string(), m_image);
    ++m_written;
    if (std::find(m_plan.sheet.begin(), m_plan.sheet.end(), frame) == m_plan.sheet.end()) return;
    render::Image tile = render::shrink(m_image, m_width >= 320 ? 2 : 1);
    char label[64];
    if (seconds >= 0.0) std::snprintf(label, sizeof label, "frame %d   t = %.2f s", frame, seconds);
    else std::snprintf(label, sizeof label, "frame %d", frame);
    const uint8_t ink[3] = {226, 228, 234};  // light, on the dark background
    render::drawText(tile, 6, 6, label, tile.width >= 300 ? 2 : 1, ink);
    m_sheet.push_back(std::move(tile));
  }

  fs::path writeSheet() const {
    const uint8_t background[3] = {uint8_t(render::kBackground.r * 255.0f + 0.5f),
                                   uint8_t(render::kBackground.g * 255.0f + 0.5f),
                                   uint8_t(render::kBackground.b * 255.0f + 0.5f)};
    const fs::path sheetPath = m_outDir / "contact_sheet.png";
    render::writePng(sheetPath.string(), render::contactSheet(m_sheet, 4, 4, background));
    return sheetPath;
  }

 private:
  const RenderArgs& m_args;
  int m_width, m_height;
  fs::path m_outDir;
  FramePlan m_plan;
  int m_frames;
  CameraChoice m_camera;
  std::unique_ptr<render::HeadlessContext> m_context;
  render::OffscreenTarget m_target;
  render::WorldPainter m_painter;
  render::WorldView m_view;
  float m_restDistance = 0.0f;
  render::Image m_image;
  std::vector<render::Image> m_sheet;
  int m_written = 0;
};

// Real time: `fps` frames drawn per second (clamped to [1, 60]). Returns the
// video's path, or "" (with a warning) when ffmpeg failed.
std::string makeVideo(const fs::path& outDir, double fps) {
  const fs::path mp4 = outDir / "render.mp4";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.3f", std::clamp(fps, 1.0, 60.0));
  // Run inside the folder: its name may hold the glob's own characters.
  const std::string command = "cd " + quoted(outDir.string()) + " && ffmpeg -y -loglevel error -framerate " +
                              std::string(rate) +
                              " -pattern_type glob -i 'frame_*.png' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' "
                              "-pix_fmt yuv420p -c:v libx264 render.mp4";
  if (std::system(command.c_str()) == 0) return mp4.string();
  std::fprintf(stderr, "csmfrac: warning: ffmpeg failed; the PNG frames are in %s\n", oneLine(outDir.string()).c_str());
  return "";
}

// The time of each frame of a run, from its timings.csv (empty when it has none).
std::map<int, double> runFrameTimes(const fs::path& runDir) {
  std::map<int, double> times;
  std::ifstream in(runDir / "timings.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    int frame = 0;
    double seconds = 0.0;
    if (std::sscanf(line.c_str(), "%d,%lf", &frame, &seconds) == 2) times[frame] = seconds;
  }
  return times;
}

struct Drawn {
  std::string name;  // what was drawn: the scene's name or the run's folder
  int frames = 0;    // simulated, or the run's last frame
  double fps = 30.0;
  std::string pieces;  // "6 fracture events, 3 pieces"
};

int finishRender(const RenderArgs& args, FrameDrawer& drawer, const Drawn& drawn, const fs::path& outDir, int width,
                 int height) {
  const fs::path sheetPath = drawer.writeSheet();
  std::string video;
  const bool haveFfmpeg = !args.noVideo && std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  if (haveFfmpeg) video = makeVideo(outDir, drawn.fps);
  if (!args.quiet) {
    std::printf("csmfrac: %s: %d frames, %d drawn (%dx%d, %s) to %s\n", oneLine(drawn.name).c_str(), drawn.frames,
                drawer.written(), width, height, drawer.renderer().c_str(), oneLine(outDir.string()).c_str());
    if (!drawn.pieces.empty()) std::printf("  %s\n", drawn.pieces.c_str());
    if (!video.empty()) std::printf("  video: %s\n", oneLine(video).c_str());
    else if (!args.noVideo && haveFfmpeg) std::printf("  no video: ffmpeg failed (see above)\n");
  }
  // A warning, so --quiet does not hide it: the video was asked for.
  if (!args.noVideo && !haveFfmpeg)
    std::fprintf(stderr,
                 "csmfrac: warning: no video: ffmpeg is not installed (scripts/install-deps.sh --video installs it; "
                 "--no-video skips the video)\n");
  std::printf("contact sheet: %s\n", oneLine(sheetPath.string()).c_str());
  return 0;
}

// --from RUN: the frames a run wrote, read back from its surface OBJs.
int renderRun(const RenderArgs& args, int width, int height) {
  const fs::path runDir = args.from;
  const std::vector<int> available = runSurfaceFrames(runDir.string());
  if (available.empty())
    throw Error(ErrorKind::Io,
                args.from + ": the run has no surface OBJ frames to draw (output.surface_obj was false?)");
  const fs::path outDir = args.out.empty() ? runDir / "render" : fs::path(args.out);
  requireWritableFolder(outDir.string());
  const FramePlan plan = planFrames(available, args.every);
  FrameDrawer drawer(args, width, height, outDir, plan, available.back());
  const std::map<int, double> times = runFrameTimes(runDir);
  // The rest shape frames the camera: the rest surface of the first frame, if written.
  const fs::path restObj = runDir / "frames" / frameFileName("rest_surface", available.front(), "obj");
  std::error_code ec;
  SurfaceFrame first = readSurfaceFrame(
      (fs::is_regular_file(restObj, ec) ? restObj : runDir / "frames" / frameFileName("surface", available.front(), "obj")).string());
  drawer.setRest(first.positions);
  ProgressBar progress(!args.quiet);
  int done = 0;
  const int total = int(std::count_if(available.begin(), available.end(), [&](int f) { return drawer.wanted(f); }));
  for (int frame : available) {
    if (!drawer.wanted(frame)) continue;
    if (interruptRequested()) {
      progress.finish();
      std::fprintf(stderr, "csmfrac: %s: interrupted; %d frames drawn in %s\n", oneLine(args.from).c_str(),
                   drawer.written(), oneLine(outDir.string()).c_str());
      return kInterruptedStatus;
    }
    const SurfaceFrame f = readSurfaceFrame((runDir / "frames" / frameFileName("surface", frame, "obj")).string());
    const auto t = times.find(frame);
    drawer.draw(f.positions, f.surface, frame, t == times.end() ? -1.0 : t->second);
    progress.update(++done, total);
  }
  progress.finish();
  Drawn drawn{args.from, int(available.size()), 30.0, ""};
  // Real time, from the times of the first and last frames drawn.
  if (plan.drawn.size() >= 2 && times.count(plan.drawn.front()) && times.count(plan.drawn.back())) {
    const double span = times.at(plan.drawn.back()) - times.at(plan.drawn.front());
    if (span > 0.0) drawn.fps = double(plan.drawn.size() - 1) / span;
  }
  return finishRender(args, drawer, drawn, outDir, width, height);
}

int renderMain(const RenderArgs& args) {
  int width = 0, height = 0;
  parseSizeOption(args.size, 16, "800x600", width, height);
  if (!args.camera.empty()) parseCamera(args.camera);  // checked before anything is drawn
  if (args.from.empty() == args.scene.empty())
    throw Error(ErrorKind::Usage, "render: give a scene to simulate or --from RUN_DIR to draw, not both or neither");
  if (!args.from.empty()) {
    if (!args.sets.empty() || args.frames > 0 || args.threads > 0 || !args.backend.backend.empty() || args.backend.gpu >= 0)
      throw Error(ErrorKind::Usage,
                  "render --from draws a run as it was written: --set, --frames, --threads, --backend and --gpu do not apply");
    return renderRun(args, width, height);
  }
  std::vector<std::string> overrides = args.sets;
  if (args.frames > 0) overrides.push_back("frames=" + std::to_string(args.frames));
  if (args.threads > 0) overrides.push_back("solver.threads=" + std::to_string(args.threads));
  appendBackendOverrides(args.backend, overrides);
  Scene scene = loadScene(args.scene, overrides);
  const fs::path outDir = args.out.empty() ? fs::path(scene.output.dir) / "render" : fs::path(args.out);
  std::vector<int> available(std::size_t(scene.frames) + 1);
  for (int f = 0; f <= scene.frames; ++f) available[std::size_t(f)] = f;
  // The context first: without one nothing is simulated or written.
  FrameDrawer drawer(args, width, height, outDir, planFrames(available, args.every), scene.frames);
  // Checked now; an earlier render's frames there go only once the world
  // is built and its first frame drawn (clearOldRender).
  requireWritableFolder(outDir.string());

  ProgressBar progress(!args.quiet);
  RunOptions options;
  options.writeFiles = false;
  options.onFrame = [&](int frame, int frames) { progress.update(frame, frames); };
  options.onWarning = [&](const std::string& warning) {
    progress.finish();  // the warning on a line of its own; the bar goes on below
    std::fprintf(stderr, "csmfrac: warning: %s\n", oneLine(scene.path + ": " + warning).c_str());
  };
  options.onWorld = [&](const World& world, int frame) {
    if (frame == 0) drawer.setRest(world.restPositions(), world.settings().colliders);
    // The frame a run stops at (Ctrl-C) is drawn, as the last one is.
    if (!drawer.wanted(frame) && !interruptRequested()) return;
    drawer.draw(world.positions(), world.surface(), frame, world.time());
  };
  RunSummary summary = runScene(scene, options);
  progress.finish();
  if (summary.interrupted) {  // the frames drawn so far stay; no sheet or video of half a run
    std::fprintf(stderr, "csmfrac: %s: interrupted after frame %d; %d frames drawn in %s\n",
                 oneLine(scene.path).c_str(), summary.frames, drawer.written(), oneLine(outDir.string()).c_str());
    return kInterruptedStatus;
  }
  Drawn drawn{summary.scene, summary.frames, 0.0, ""};
  // Real time: a drawn frame lasts `every` frames of dt * substeps each.
  drawn.fps = 1.0 / (scene.world.solver.dtSeconds * scene.world.solver.substeps * args.every);
  drawn.pieces = std::to_string(summary.fractureEvents) + " fracture events, " + std::to_string(summary.pieces) +
                 (summary.pieces == 1 ? " piece" : " pieces");
  return finishRender(args, drawer, drawn, outDir, width, height);
}

}  // namespace

void addRenderCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a scene (simulated now) or a run (--from) off screen: PNG frames, contact_sheet.png (labelled), "
                "render.mp4 (with ffmpeg)");
  cmd->add_option("scene", args->scene, "Scene file (JSON, see docs/scenes.md) to simulate and draw");
  cmd->add_option("--from", args->from, "Draw a run already simulated (csmfrac run --out DIR) instead of a scene");
  cmd->add_option("--out,-o", args->out,
                  "Output directory (default: the scene's output.dir/render, or RUN_DIR/render with --from)");
  cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT (default 800x600)");
  cmd->add_option("--every", args->every, "Draw every Nth frame (default 5; the last frame always)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--camera", args->camera,
                  "AZ,EL[,DIST]: degrees about the vertical, degrees above the horizon, distance (default: framed)");
  cmd->add_option("--frames", args->frames, "Number of frames (overrides the scene)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--threads", args->threads, "Worker threads (overrides solver.threads)")->check(CLI::Range(1, 256));
  addBackendOptions(*cmd, args->backend);
  cmd->add_option("--set", args->sets, "Override a scene value: key.path=value (repeatable)");
  cmd->add_flag("--pieces", args->pieces, "Each piece in its own colour");
  cmd->add_flag("--wireframe", args->wireframe, "Triangle edges over the faces");
  cmd->add_flag("--no-video", args->noVideo, "Do not make render.mp4 even when ffmpeg is installed");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar and no summary (the contact sheet's path is printed)");
  cmd->callback([args, &action] { action = [args] { return renderMain(*args); }; });
}

}  // namespace csmfrac::cli
