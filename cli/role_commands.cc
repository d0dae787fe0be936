// rilo learner, rilo discriminator, rilo scorer, rilo actor: one role of a training run per process
// (runner/role_processes.h), from the same run config as rilo train plus its deployment
// section. deploy/launch.sh starts them on one machine; deploy/slurm/ on a cluster.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/config_flags.h"
#include "cli/run_summary.h"
#include "common/error.h"
#include "runner/role_processes.h"

namespace rilo::cli {
namespace {

struct RoleFlags {
  ConfigFlags config;
  std::string out;
  bool resume = false;
  bool force = false;
  bool quiet = false;
  int id = 0;
};

constexpr const char* kFooter =
    "Each flag sets the config field named in [brackets] (proto/rilo/train_config.proto). The\n"
    "roles meet at the endpoints of its deployment section (default: ipc:// sockets in the run\n"
    "folder, one machine); any start order works, and a role that waits longer than\n"
    "deployment.peer_timeout_s for its peer stops with exit code 3.";

void AddRoleFlags(CLI::App* cmd, RoleFlags* f, bool owns_folder) {
  cmd->footer(kFooter);
  cmd->add_option("--out", f->out,
                  owns_folder ? "the run folder (config.pbtxt, metrics.csv, checkpoints, logs/)"
                              : "the run folder the learner writes (logs/ here too)")
      ->required();
  AddConfigFlags(cmd, &f->config);
}

runner::RoleProcessOptions OptionsOf(const RoleFlags& f) {
  // A role's stdout is a log file under a launcher: each line must be there at once, and
  // stay there if the process is killed (a full buffer dies with it).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  runner::RoleProcessOptions o;
  o.out = f.out;
  o.resume = f.resume;
  o.overwrite = f.force;
  o.progress = !f.quiet;
  o.actor_id = f.id;
  o.scorer_id = f.id;
  return o;
}

// A role stopped by a signal has saved what it keeps; say so with the exit code for it.
void ThrowIfInterrupted(const std::atomic<bool>& stop, const std::string& what) {
  if (stop.load()) throw Interrupted(what + " stopped by a signal after saving its state");
}

void RunLearner(const RoleFlags& f) {
  // A resume takes the stored config as its base, as rilo train --resume does.
  const TrainConfig config = LoadConfig(f.config, f.resume ? f.out : std::string());
  const std::atomic<bool>& stop = StopOnSignals();
  const runner::TrainingSummary s = runner::RunLearnerProcess(config, OptionsOf(f), stop);
  PrintLearnerSummary(s, "learner ");
  ThrowIfInterrupted(stop, "learner");
}

void RunDiscriminator(const RoleFlags& f) {
  const TrainConfig config = LoadConfig(f.config);
  const std::atomic<bool>& stop = StopOnSignals();
  const runner::DiscriminatorProcessSummary s =
      runner::RunDiscriminatorProcess(config, OptionsOf(f), stop);
  std::printf(
      "discriminator: %llu received, %llu malformed, %llu rejected; %llu scored, %llu passed "
      "(tau = 0), %llu forwarded, %llu unsent; %llu D updates\n",
      static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.malformed),
      static_cast<unsigned long long>(s.rejected), static_cast<unsigned long long>(s.scored),
      static_cast<unsigned long long>(s.passed), static_cast<unsigned long long>(s.forwarded),
      static_cast<unsigned long long>(s.unsent), static_cast<unsigned long long>(s.updates));
  ThrowIfInterrupted(stop, "discriminator");
}

void RunScorer(const RoleFlags& f) {
  const TrainConfig config = LoadConfig(f.config);
  const std::atomic<bool>& stop = StopOnSignals();
  const runner::ScorerProcessSummary s = runner::RunScorerProcess(config, OptionsOf(f), stop);
  std::printf(
      "scorer %d: %llu received, %llu malformed, %llu rejected; %llu scored, %llu passed "
      "(tau = 0), %llu forwarded, %llu unsent; %llu D weights applied, the last of update %lld\n",
      f.id, static_cast<unsigned long long>(s.received),
      static_cast<unsigned long long>(s.malformed), static_cast<unsigned long long>(s.rejected),
      static_cast<unsigned long long>(s.scored), static_cast<unsigned long long>(s.passed),
      static_cast<unsigned long long>(s.forwarded), static_cast<unsigned long long>(s.unsent),
      static_cast<unsigned long long>(s.weights_applied), static_cast<long long>(s.d_version));
  ThrowIfInterrupted(stop, "scorer");
}

void RunActor(const RoleFlags& f) {
  const TrainConfig config = LoadConfig(f.config);
  const std::atomic<bool>& stop = StopOnSignals();
  const runner::ActorProcessSummary s = runner::RunActorProcess(config, OptionsOf(f), stop);
  std::printf(
      "actor %d: %llu episodes sent (%llu env steps, %llu sends waited out a full queue), %llu "
      "of them not confirmed by the learner at exit; %llu weight updates applied, %llu "
      "malformed\n",
      f.id, static_cast<unsigned long long>(s.episodes_sent),
      static_cast<unsigned long long>(s.env_steps), static_cast<unsigned long long>(s.send_retries),
      static_cast<unsigned long long>(s.unconfirmed),
      static_cast<unsigned long long>(s.updates_applied),
      static_cast<unsigned long long>(s.updates_malformed));
  ThrowIfInterrupted(stop, "actor");
}

}  // namespace

void AddRoleCommands(CLI::App& app) {
  {
    CLI::App* cmd = app.add_subcommand(
        "learner", "the learner as a process: learns from the actors' (or scored) episodes");
    auto f = std::make_shared<RoleFlags>();
    AddRoleFlags(cmd, f.get(), /*owns_folder=*/true);
    cmd->add_flag("--resume", f->resume,
                  "continue the run in --out (its config.pbtxt is the base; flags may change "
                  "only its resumable fields)");
    cmd->add_flag("--force", f->force, "start over in a folder that holds a run");
    cmd->add_flag("--quiet", f->quiet, "no progress line");
    cmd->callback([f] { RunLearner(*f); });
  }
  {
    CLI::App* cmd = app.add_subcommand(
        "discriminator", "the discriminator as a process: scores actors' episodes for the learner");
    auto f = std::make_shared<RoleFlags>();
    AddRoleFlags(cmd, f.get(), /*owns_folder=*/false);
    cmd->add_flag("--resume", f->resume,
                  "restore D from the newest checkpoints/disc-*.pt in --out that loads");
    cmd->callback([f] { RunDiscriminator(*f); });
  }
  {
    CLI::App* cmd = app.add_subcommand(
        "scorer",
        "one scorer as a process: scores episodes with the discriminator's broadcast D "
        "(discriminator_scorers > 0)");
    auto f = std::make_shared<RoleFlags>();
    AddRoleFlags(cmd, f.get(), /*owns_folder=*/false);
    cmd->add_option("--id", f->id, "the scorer's id (0-15999)")
        ->required()
        ->check(CLI::Range(0, 15999));
    cmd->callback([f] { RunScorer(*f); });
  }
  {
    CLI::App* cmd =
        app.add_subcommand("actor", "one actor as a process: acts with the learner's weights");
    auto f = std::make_shared<RoleFlags>();
    AddRoleFlags(cmd, f.get(), /*owns_folder=*/false);
    cmd->add_option("--id", f->id, "the actor's id, stable over its restarts (0-1000000)")
        ->required()
        ->check(CLI::Range(0, 1000000));
    cmd->callback([f] { RunActor(*f); });
  }
}

}  // namespace rilo::cli
