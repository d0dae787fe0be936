// rilo train: loads the config (defaults, then --config FILE, then flags), and runs the
// learner and actors in one process (runner/training_run.h).
#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/config_flags.h"
#include "cli/run_summary.h"
#include "common/error.h"
#include "rilo/train_config.pb.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"
#include "runner/training_run.h"

namespace rilo::cli {
namespace {

struct TrainFlags {
  ConfigFlags config;
  std::string out;
  std::string resume;
  bool print_config = false;
  bool force = false;
  bool quiet = false;
};

void RunTrain(const TrainFlags& f) {
  const TrainConfig config = LoadConfig(f.config, f.resume);
  runner::TrainingRunOptions options;
  options.progress = !f.quiet;
  options.resume = !f.resume.empty();
  options.out = options.resume ? f.resume : f.out;
  options.overwrite = f.force;
  if (f.print_config) {
    std::fputs(runner::FormatTrainConfig(config).c_str(), stdout);
    return;
  }
  if (options.out.empty()) throw InputError("--out is required (the run folder), or --resume DIR");
  const std::atomic<bool>& stop = StopOnSignals();
  const runner::TrainingSummary s = runner::RunTraining(config, options, stop);
  PrintLearnerSummary(s, "");
  if (s.discriminator) {
    std::printf(
        "discriminator: %llu episodes scored, %llu passed (tau = 0), %llu malformed, %llu "
        "rejected; %llu D updates\n",
        static_cast<unsigned long long>(s.scored), static_cast<unsigned long long>(s.passed),
        static_cast<unsigned long long>(s.discriminator_malformed),
        static_cast<unsigned long long>(s.discriminator_rejected),
        static_cast<unsigned long long>(s.discriminator_updates));
  }
  std::printf(
      "run folder %s: config.pbtxt, metrics.csv, events.out.tfevents.* (TensorBoard), "
      "checkpoints/, policy.pb\n",
      options.out.c_str());
  if (stop.load()) {
    throw Interrupted(
        "train stopped by a signal after its final checkpoint; continue with "
        "rilo train --resume " +
        options.out);
  }
}

}  // namespace

const TrainConfig& DefaultTrainConfigCached() {
  static const TrainConfig config = runner::DefaultTrainConfig();
  return config;
}

void AddTrainCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("train", "train a policy with A2C (learner + actors)");
  cmd->footer(
      "Each flag sets the config field named in [brackets] (proto/rilo/train_config.proto).");
  auto f = std::make_shared<TrainFlags>();
  cmd->add_option("--out", f->out,
                  "run folder to create (config.pbtxt, metrics.csv, checkpoints, policy); "
                  "required unless --resume");
  cmd->add_option("--resume", f->resume,
                  "continue the run in this folder; flags may change only the config fields " +
                      runner::ResumableFieldList() + " (--steps sets env_steps)")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--print-config", f->print_config, "print the effective config and exit");
  cmd->add_flag("--force", f->force, "start over in a folder that holds a run");
  cmd->add_flag("--quiet", f->quiet, "no progress line");
  AddConfigFlags(cmd, &f->config);
  cmd->callback([f] { RunTrain(*f); });
}

}  // namespace rilo::cli
