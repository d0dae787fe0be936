// `rilo`: the command line of the system. main only builds the command tree and reports
// errors; each subcommand lives in its own file.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "common/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "rilo: reinforced imitation learning from state-only observations across action "
      "spaces"};
  app.require_subcommand(1);
  app.fallthrough(false);
  rilo::cli::AddEnvCommand(app);
  rilo::cli::AddDemosCommand(app);
  rilo::cli::AddLogCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const rilo::InputError& e) {
    std::fprintf(stderr, "rilo: error: %s\n", e.what());
    return 2;
  } catch (const rilo::IoError& e) {
    std::fprintf(stderr, "rilo: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
