// `csmfrac render SCENE`: simulate a scene and draw it off screen (EGL, no
// display needed): one PNG per drawn frame, contact_sheet.png (a grid of a
// few of them), and render.mp4 when ffmpeg is installed.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
  std::string out;
  std::string size = "800x600";
  int every = 5;
  std::string camera;
  int frames = 0;
  int threads = 0;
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

int renderMain(const RenderArgs& args) {
  int width = 0, height = 0;
  parseSizeOption(args.size, 16, "800x600", width, height);
  CameraChoice camera;
  if (!args.camera.empty()) camera = parseCamera(args.camera);
  std::vector<std::string> overrides = args.sets;
  if (args.frames > 0) overrides.push_back("frames=" + std::to_string(args.frames));
  if (args.threads > 0) overrides.push_back("solver.threads=" + std::to_string(args.threads));
  Scene scene = loadScene(args.scene, overrides);
  const fs::path outDir = args.out.empty() ? fs::path(scene.output.dir) / "render" : fs::path(args.out);

  // The context first: without one nothing is simulated or written.
  std::unique_ptr<render::HeadlessContext> context = render::HeadlessContext::create();
  render::OffscreenTarget target(width, height);
  render::WorldPainter painter;

  // Checked now; an earlier render's frames there go only once the world
  // is built and its first frame drawn (clearOldRender).
  requireWritableFolder(outDir.string());

  // Frames drawn: 0, every, 2 every, ..., and the last. The contact sheet
  // shows up to 12 of them, evenly spaced, at half size.
  std::vector<int> drawn;
  for (int f = 0; f <= scene.frames; f += args.every) drawn.push_back(f);
  if (drawn.back() != scene.frames) drawn.push_back(scene.frames);
  const int sheetCount = int(std::min<std::size_t>(12, drawn.size()));
  std::vector<int> sheetFrames;
  for (int k = 0; k < sheetCount; ++k)
    sheetFrames.push_back(drawn[sheetCount == 1 ? 0 : std::size_t(k) * (drawn.size() - 1) / std::size_t(sheetCount - 1)]);
  const int shrinkBy = width >= 320 ? 2 : 1;
  std::vector<render::Image> sheet;

  render::WorldView view;
  bool viewSet = false;
  render::Image image{width, height, {}};
  int written = 0;
  ProgressBar progress(!args.quiet);
  RunOptions options;
  options.writeFiles = false;
  options.onFrame = [&](int frame, int frames) { progress.update(frame, frames); };
  options.onWorld = [&](const World& world, int frame) {
    if (!viewSet) {
      view = render::defaultView(world);
      if (!args.camera.empty()) {
        view.camera.azimuth = camera.azimuth;
        view.camera.elevation = camera.elevation;
        if (camera.distance > 0.0f) view.camera.distance = camera.distance;
      }
      view.surface.pieceColors = args.pieces;
      view.frame.wireframe = args.wireframe;
      viewSet = true;
    }
    // The frame a run stops at (Ctrl-C) is drawn, as the last one is.
    if (frame % args.every != 0 && frame != scene.frames && !interruptRequested()) return;
    if (written == 0) clearOldRender(outDir);
    target.bind();
    painter.paint(world, view, width, height);
    target.read(image.rgb);
    render::writePng((outDir / frameFile(frame, scene.frames)).string(), image);
    ++written;
    if (std::find(sheetFrames.begin(), sheetFrames.end(), frame) != sheetFrames.end())
      sheet.push_back(render::shrink(image, shrinkBy));
  };
  RunSummary summary = runScene(scene, options);
  progress.finish();
  if (summary.interrupted) {  // the frames drawn so far stay; no sheet or video of half a run
    std::fprintf(stderr, "csmfrac: %s: interrupted after frame %d; %d frames drawn in %s\n",
                 oneLine(scene.path).c_str(), summary.frames, written, oneLine(outDir.string()).c_str());
    return kInterruptedStatus;
  }

  const uint8_t background[3] = {uint8_t(render::kBackground.r * 255.0f + 0.5f),
                                 uint8_t(render::kBackground.g * 255.0f + 0.5f),
                                 uint8_t(render::kBackground.b * 255.0f + 0.5f)};
  const fs::path sheetPath = outDir / "contact_sheet.png";
  render::writePng(sheetPath.string(), render::contactSheet(sheet, 4, 4, background));

  std::string video;
  const bool haveFfmpeg = !args.noVideo && std::system("command -v ffmpeg >/dev/null 2>&1") == 0;
  if (haveFfmpeg) {
    // Real time: a drawn frame lasts `every` frames of dt * substeps each.
    const double seconds = scene.world.solver.dtSeconds * scene.world.solver.substeps * args.every;
    const double fps = std::clamp(1.0 / seconds, 1.0, 60.0);
    const fs::path mp4 = outDir / "render.mp4";
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.3f", fps);
    // Run inside the folder: its name may hold the glob's own characters.
    const std::string command = "cd " + quoted(outDir.string()) + " && ffmpeg -y -loglevel error -framerate " +
                                std::string(rate) +
                                " -pattern_type glob -i 'frame_*.png' -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' "
                                "-pix_fmt yuv420p -c:v libx264 render.mp4";
    if (std::system(command.c_str()) == 0) video = mp4.string();
    else std::fprintf(stderr, "csmfrac: warning: ffmpeg failed; the PNG frames are in %s\n", oneLine(outDir.string()).c_str());
  }

  if (!args.quiet) {
    std::printf("csmfrac: %s: %d frames simulated, %d drawn (%dx%d, %s) to %s\n", oneLine(summary.scene).c_str(),
                summary.frames, written, width, height, context->renderer().c_str(), oneLine(outDir.string()).c_str());
    std::printf("  %llu fracture events, %u piece%s\n", static_cast<unsigned long long>(summary.fractureEvents),
                summary.pieces, summary.pieces == 1 ? "" : "s");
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

}  // namespace

void addRenderCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Simulate a scene and draw it off screen: PNG frames, contact_sheet.png, render.mp4 (with ffmpeg)");
  cmd->add_option("scene", args->scene, "Scene file (JSON, see docs/scenes.md)")->required();
  cmd->add_option("--out,-o", args->out, "Output directory (default: the scene's output.dir/render)");
  cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT (default 800x600)");
  cmd->add_option("--every", args->every, "Draw every Nth frame (default 5; the last frame always)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--camera", args->camera,
                  "AZ,EL[,DIST]: degrees about the vertical, degrees above the horizon, distance (default: framed)");
  cmd->add_option("--frames", args->frames, "Number of frames (overrides the scene)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--threads", args->threads, "Worker threads (overrides solver.threads)")->check(CLI::Range(1, 256));
  cmd->add_option("--set", args->sets, "Override a scene value: key.path=value (repeatable)");
  cmd->add_flag("--pieces", args->pieces, "Each piece in its own colour");
  cmd->add_flag("--wireframe", args->wireframe, "Triangle edges over the faces");
  cmd->add_flag("--no-video", args->noVideo, "Do not make render.mp4 even when ffmpeg is installed");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar and no summary (the contact sheet's path is printed)");
  cmd->callback([args, &action] { action = [args] { return renderMain(*args); }; });
}

}  // namespace csmfrac::cli
