// The run config on a command line, shared by rilo train and the role commands (rilo
// learner, discriminator, actor): the defaults (or, for a resume, the run's stored config),
// then the recipe (--recipe, else the one --config FILE names), then --config FILE, then one
// flag per TrainConfig field marked (flag) in proto/rilo/train_config.proto, then
// --no-env-reward. Thread safety: main's thread only.
#ifndef RILO_CLI_CONFIG_FLAGS_H_
#define RILO_CLI_CONFIG_FLAGS_H_

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "rilo/train_config.pb.h"

namespace rilo::cli {

struct ConfigFlags {
  std::string config_file;
  std::string recipe;          // --recipe; empty: the file's, else rilo
  bool no_env_reward = false;  // sets env_reward_weight to 0
  // Each applies one given flag to a config.
  std::vector<std::function<void(TrainConfig*)>> overrides;
};

// Registers --config, --recipe, the field flags and --no-env-reward on `cmd`.
void AddConfigFlags(CLI::App* cmd, ConfigFlags* flags);

// The effective config, validated. With `resume` (a run folder) the base is its stored config,
// --config is refused, and a change to a field that is not resumable is refused by name.
TrainConfig LoadConfig(const ConfigFlags& flags, const std::string& resume = {});

// Installs SIGINT / SIGTERM handlers that set the returned flag (the commands' stop).
const std::atomic<bool>& StopOnSignals();

}  // namespace rilo::cli

#endif  // RILO_CLI_CONFIG_FLAGS_H_
