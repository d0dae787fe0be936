// `rilo`: the command line of the system. main only builds the command tree and reports
// errors; each subcommand lives in its own file. Every error ends here, reported on stderr
// with one exit-code scheme (kExitCodes below, shown in --help).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include <torch/version.h>
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "common/allocator.h"
#include "common/error.h"
#include "common/logging.h"

namespace {

constexpr const char* kExitCodes =
    "Exit codes: 0 done; 1 an input file is damaged, foreign or of the wrong kind, or the\n"
    "system failed (cannot read, write or create); 2 the command line or the config is wrong\n"
    "(the message names it); 3 a role of a distributed job lost its peer (no weights or\n"
    "trajectories within the deployment's peer_timeout_s) after saving its state; 130 stopped\n"
    "by Ctrl-C / SIGTERM after saving its work (rilo train: a final checkpoint).";

int Report(const char* what) {
  std::fprintf(stderr, "rilo: error: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  rilo::KeepFreedMemoryForReuse();  // before any thread: common/allocator.h
  CLI::App app{
      "rilo: reinforced imitation learning from state-only observations across action "
      "spaces",
      "rilo"};
  app.require_subcommand(0, 1);
  app.fallthrough(false);
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("rilo ") + RILO_VERSION + " (" + RILO_BUILD_TYPE +
                                        " build, " + __VERSION__ + ", LibTorch " + TORCH_VERSION +
                                        ")");
  // An option callback runs while the line is parsed, before the command runs.
  app.add_option_function<std::string>(
      "--log-level", [](const std::string& level) { rilo::SetLogLevel(level); },
      std::string("the role loggers' level (before the command): ") + rilo::LogLevelNames() +
          " (default info)");
  rilo::cli::AddEnvCommand(app);
  rilo::cli::AddDemosCommand(app);
  rilo::cli::AddLogCommand(app);
  rilo::cli::AddTrainCommand(app);
  rilo::cli::AddEvalCommand(app);
  rilo::cli::AddRewardCommand(app);
  rilo::cli::AddRoleCommands(app);
  rilo::cli::AddReplayCommand(app);
  rilo::cli::AddStatusCommand(app);
  rilo::cli::AddKeysCommand(app);
  app.add_subcommand("help", "list the commands (rilo COMMAND --help for one)");
  // The top-level help, made before parsing (afterwards CLI11 shows the chosen command's).
  const std::string help = app.help();
  if (argc == 1) {
    // No command: say which there are; it is still a usage error for scripts.
    std::fputs(help.c_str(), stderr);
    return 2;
  }
  // CLI11 would only say "a subcommand is required"; name the bad word and the choices.
  if (argv[1][0] != '-') {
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
    if (app.got_subcommand("help")) {
      std::fputs(help.c_str(), stdout);
    } else if (app.get_subcommands().empty()) {
      std::fputs(help.c_str(), stderr);
      return 2;
    }
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const rilo::DataError& e) {
    return Report(e.what());
  } catch (const rilo::InputError& e) {
    std::fprintf(stderr, "rilo: error: %s\n", e.what());
    return 2;
  } catch (const rilo::Interrupted& e) {
    std::fprintf(stderr, "rilo: %s\n", e.what());
    return 130;
  } catch (const rilo::PeerLost& e) {
    std::fprintf(stderr, "rilo: error: %s\n", e.what());
    return 3;
  } catch (const rilo::IoError& e) {
    return Report(e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return Report(e.what());
  } catch (const std::bad_alloc&) {
    return Report("out of memory (a size flag too large for this machine?)");
  } catch (const std::exception& e) {
    return Report(e.what());
  } catch (...) {
    return Report("an unknown failure");
  }
  return 0;
}
