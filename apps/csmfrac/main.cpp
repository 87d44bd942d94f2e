// csmfrac: command-line front end. Errors end as one line on stderr and a
// non-zero exit status: 2 for usage errors, 130 when interrupted, 1 for
// everything else.
#include <csignal>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "csmfrac/error.hpp"

namespace {

// The first SIGINT or SIGTERM asks the work to stop at its next safe point
// (a run at a frame boundary, with its summary marked interrupted and no
// temporary file left; TetGen's child killed); a second one ends the
// process at once, as the default would.
extern "C" void onStopSignal(int signal) {
  if (csmfrac::interruptRequested()) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  csmfrac::requestInterrupt();
}

void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and looks at the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"csmfrac: real-time fracture of elastic solids with Clustered Shape Matching"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "csmfrac 0.1.0");
  csmfrac::cli::Action action;
  csmfrac::cli::addRunCommand(app, action);
  csmfrac::cli::addMeshCommands(app, action);
  csmfrac::cli::addBenchCommand(app, action);
  csmfrac::cli::addRenderCommand(app, action);
  csmfrac::cli::addViewCommand(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "csmfrac: error: %s (see csmfrac --help)\n", csmfrac::oneLine(e.what()).c_str());
    return 2;
  }
  installStopHandlers();
  try {
    return action ? action() : 2;
  } catch (const csmfrac::Error& e) {
    std::fprintf(stderr, "csmfrac: error: %s\n", e.what());
    if (e.kind() == csmfrac::ErrorKind::Interrupted) return csmfrac::cli::kInterruptedStatus;
    return e.kind() == csmfrac::ErrorKind::Usage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "csmfrac: internal error: %s\n", csmfrac::oneLine(e.what()).c_str());
    return 1;
  }
}
