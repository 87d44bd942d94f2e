// csmfrac: command-line front end. Errors end as one line on stderr and a
// non-zero exit status: 2 for usage errors, 1 for everything else.
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "csmfrac/error.hpp"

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
  try {
    return action ? action() : 2;
  } catch (const csmfrac::Error& e) {
    std::fprintf(stderr, "csmfrac: error: %s\n", e.what());
    return e.kind() == csmfrac::ErrorKind::Usage ? 2 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "csmfrac: internal error: %s\n", csmfrac::oneLine(e.what()).c_str());
    return 1;
  }
}
