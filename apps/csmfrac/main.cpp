// csmfrac: command-line front end. Errors end as one line on stderr and a
// non-zero exit status: 2 for usage errors, 3 for an unstable run under
// --strict, 1 for everything else; a command stopped by SIGINT or SIGTERM
// cleans up and then ends by that signal (130 or 143 in a shell).
#include <signal.h>

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "csmfrac/error.hpp"

namespace {

// The signal that asked the work to stop (0: none).
volatile std::sig_atomic_t g_stopSignal = 0;

// The first SIGINT or SIGTERM asks the work to stop at its next safe point
// (a run at a frame boundary, with its summary marked interrupted and no
// temporary file left; TetGen's child killed); a second one ends the
// process at once, as the default would.
extern "C" void onStopSignal(int signal) {
  if (g_stopSignal != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stopSignal = signal;
  csmfrac::requestInterrupt();
}

// A signal the process was started with ignored (a background job of a
// non-interactive shell ignores SIGINT) stays ignored, by convention.
void installStopHandlers() {
  for (int signal : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (sigaction(signal, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and looks at the flag
    sigaction(signal, &action, nullptr);
  }
}

// After a clean stop the process still ends by the signal, so that the
// shell running it sees an interrupt (130 for SIGINT, 143 for SIGTERM) and
// stops a script's loop, as it would had we not caught it.
int endByStopSignal(int status) {
  if (g_stopSignal == 0) return status;
  std::fflush(nullptr);
  std::signal(g_stopSignal, SIG_DFL);
  std::raise(g_stopSignal);
  return status;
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
  csmfrac::cli::addExportCommand(app, action);
  csmfrac::cli::addGpuCommand(app, action);
#ifdef CSMFRAC_WITH_RENDER
  csmfrac::cli::addRenderCommand(app, action);
#endif
#ifdef CSMFRAC_WITH_VIEWER
  csmfrac::cli::addViewCommand(app, action);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = csmfrac::cli::didYouMean(app, argc, argv);
    if (message.empty()) message = e.what();
    std::fprintf(stderr, "csmfrac: error: %s (see csmfrac --help)\n", csmfrac::oneLine(message).c_str());
    return 2;
  }
  installStopHandlers();
  try {
    return endByStopSignal(action ? action() : 2);
  } catch (const csmfrac::Error& e) {
    std::fprintf(stderr, "csmfrac: error: %s\n", e.what());
    if (e.kind() == csmfrac::ErrorKind::Interrupted) return endByStopSignal(csmfrac::cli::kInterruptedStatus);
    return e.kind() == csmfrac::ErrorKind::Usage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "csmfrac: internal error: %s\n", csmfrac::oneLine(e.what()).c_str());
    return 1;
  }
}
