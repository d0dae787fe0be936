// `rilo`: the command line of the system. main only builds the command tree and reports
// errors; each subcommand lives in its own file.
#include <cstdio>
#include <string>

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
  rilo::cli::AddTrainCommand(app);
  rilo::cli::AddEvalCommand(app);
  rilo::cli::AddRewardCommand(app);
  // CLI11 would only say "a subcommand is required"; name the bad word and the choices.
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      found = found || sub->get_name() == argv[1];
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::fprintf(stderr, "rilo: error: unknown command '%s'; accepted: %s (see rilo --help)\n",
                   argv[1], known.c_str());
      return 2;
    }
  }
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
