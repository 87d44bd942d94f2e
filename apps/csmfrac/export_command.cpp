// `csmfrac export RUN --glb [--frame N] [-o FILE]`: one frame of a run
// already simulated, from its surface OBJ, as binary glTF.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "csmfrac/error.hpp"
#include "csmfrac/export.hpp"

namespace csmfrac::cli {

namespace {

struct ExportArgs {
  std::string run;
  bool glb = false;
  int frame = 0;  // 0: the last frame written
  std::string out;
  bool quiet = false;
};

int exportMain(const ExportArgs& args) {
  if (!args.glb) throw Error(ErrorKind::Usage, "export: say which format to write (--glb)");
  const std::vector<int> frames = runSurfaceFrames(args.run);
  if (frames.empty())
    throw Error(ErrorKind::Io, args.run + ": the run has no surface OBJ frames (output.surface_obj was false?)");
  const int frame = args.frame > 0 ? args.frame : frames.back();
  const std::string path = exportFrameGlb(args.run, frame, args.out);
  if (!args.quiet) std::printf("csmfrac: frame %d of %s written to %s\n", frame, args.run.c_str(), path.c_str());
  return 0;
}

}  // namespace

void addExportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* command = app.add_subcommand("export", "Write a frame of a run already simulated in another format (glTF)");
  command->add_option("run", args->run, "Run folder (csmfrac run --out DIR)")->required();
  command->add_flag("--glb", args->glb, "Binary glTF 2.0: one node piece_<id> per piece (docs/output.md)");
  command->add_option("--frame", args->frame, "Frame number (default: the last one written)")
      ->check(CLI::Range(1, 99999999));
  command->add_option("--out,-o", args->out, "File to write (default: RUN/export/surface_NNNNN.glb)");
  command->add_flag("--quiet,-q", args->quiet, "Print nothing but errors");
  command->callback([args, &action] { action = [args] { return exportMain(*args); }; });
}

}  // namespace csmfrac::cli
