// The subcommands of `rilo`. Each Add* function registers one command group on the app; the
// command's callback does the work and throws rilo::InputError / IoError for main to report.
// Thread safety: called from main only.
#ifndef RILO_CLI_COMMANDS_H_
#define RILO_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "env/doom/doom_config.h"
#include "env/grid_config.h"
#include "rilo/train_config.pb.h"

namespace rilo::cli {

void AddEnvCommand(CLI::App& app);     // rilo env show
void AddDemosCommand(CLI::App& app);   // rilo demos
void AddLogCommand(CLI::App& app);     // rilo log stat | cat
void AddTrainCommand(CLI::App& app);   // rilo train
void AddEvalCommand(CLI::App& app);    // rilo eval
void AddRewardCommand(CLI::App& app);  // rilo reward
void AddRoleCommands(CLI::App& app);   // rilo learner | discriminator | scorer | actor
void AddReplayCommand(CLI::App& app);  // rilo replay
void AddStatusCommand(CLI::App& app);  // rilo status
void AddKeysCommand(CLI::App& app);    // rilo keys

// The default TrainConfig, built once (flag defaults of rilo train).
const TrainConfig& DefaultTrainConfigCached();

// Flags shared by commands that build a grid world.
struct GridFlags {
  std::string env = "grid-f";
  std::string moves = "4-way";
  int size = 13;
  std::string start_cells = "paper";  // grid-f (env/grid_config.h)
  std::string wall_rule = "paper";    // grid-p
  std::vector<CLI::Option*> options;  // to tell whether any was given
  bool given() const {
    for (const CLI::Option* o : options) {
      if (o->count() > 0) return true;
    }
    return false;
  }
};
// `other_envs`: names --env accepts beside the grids (env show: doom-myway).
void AddGridFlags(CLI::App* command, GridFlags* flags,
                  const std::vector<std::string>& other_envs = {});
// The environment the flags name (not yet validated).
env::GridConfig GridConfigOf(const GridFlags& flags);

inline constexpr const char* kDoomEnv = "doom-myway";

// doom-myway's --spawn and --actions, for commands that take --env doom-myway.
struct DoomFlags {
  std::string spawn = "sparse";
  std::string actions = "single";
  std::vector<CLI::Option*> options;  // --spawn, --actions
  bool spawn_given() const { return options.front()->count() > 0; }
  bool actions_given() const { return options.back()->count() > 0; }
  bool given() const {
    for (const CLI::Option* o : options) {
      if (o->count() > 0) return true;
    }
    return false;
  }
};
void AddDoomFlags(CLI::App* command, DoomFlags* flags);
// Throws InputError when grid flags were given for doom-myway or doom flags for a grid.
void RequireFlagsOfOneEnv(const GridFlags& grid, const DoomFlags& doom);
env::doom::DoomConfig DoomConfigOf(const DoomFlags& flags);

}  // namespace rilo::cli

#endif  // RILO_CLI_COMMANDS_H_
