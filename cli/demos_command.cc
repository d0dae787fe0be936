// rilo demos: record expert demonstrations (states only) to a trajectory log.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "cli/output_file.h"
#include "common/error.h"
#include "common/progress.h"
#include "expert/demo_recorder.h"
#include "expert/policy_demos.h"

namespace rilo::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnDemosSignal(int) { g_stop.store(true); }

struct DemosFlags {
  GridFlags grid;
  DoomFlags doom;
  std::string expert = "auto";
  uint64_t episodes = 10000;
  uint64_t seed = 1;
  std::string out;
  bool force = false;
  bool quiet = false;
};

void RunDemos(const DemosFlags& flags) {
  const bool doom = flags.grid.env == kDoomEnv;
  // auto: the scripted expert of the environment.
  const std::string expert =
      flags.expert == "auto" ? (doom ? "geodesic" : "planner") : flags.expert;
  const bool planner = expert == "planner";
  const bool geodesic = expert == "geodesic";
  const bool scripted = planner || geodesic;
  if (!scripted && !std::filesystem::exists(expert)) {
    throw InputError("--expert " + expert +
                     ": accepted: planner (grids), geodesic (doom-myway), or a trained run "
                     "folder / policy.pb");
  }
  // A trained expert brings its env; only a doom-myway one's spawn may differ (its demos
  // recorded where the learners start, say).
  if (!scripted && (flags.grid.given() || flags.doom.actions_given())) {
    throw InputError(
        "--env, --moves, --size, --start-cells, --wall-rule and --actions come from the "
        "policy " +
        expert + "; drop them (a doom-myway policy takes --spawn)");
  }
  if (scripted && geodesic != doom) {
    throw InputError("--expert " + expert + " plays " + (planner ? "grids" : kDoomEnv) +
                     "; accepted for " + flags.grid.env + ": " + (doom ? "geodesic" : "planner") +
                     ", or a trained run folder / policy.pb");
  }
  if (scripted) RequireFlagsOfOneEnv(flags.grid, flags.doom);  // a policy's: checked on loading
  expert::DemoRecording recording;
  if (doom) {
    recording.env = DoomConfigOf(flags.doom);
  } else {
    recording.env = GridConfigOf(flags.grid);
  }
  recording.episodes = flags.episodes;
  recording.seed = flags.seed;
  recording.out = flags.out;
  recording.overwrite = flags.force;
  recording.producer = "rilo demos --expert " + expert;
  if (!scripted && flags.doom.spawn_given()) {
    recording.policy_spawn = env::doom::ParseSpawnRule(flags.doom.spawn);
  }

  RemoveOnFailure cleanup(flags.out);
  recording.stop = &g_stop;
  std::signal(SIGINT, OnDemosSignal);
  std::signal(SIGTERM, OnDemosSignal);
  std::unique_ptr<ProgressReporter> progress;
  if (!flags.quiet)
    progress = std::make_unique<ProgressReporter>("demos", flags.episodes, "episodes");
  const auto report = [&](uint64_t done) {
    if (progress) progress->Update(done);
  };
  const expert::DemoSummary summary = planner ? expert::RecordPlannerDemos(recording, report)
                                      : geodesic
                                          ? expert::RecordGeodesicDemos(recording, report)
                                          : expert::RecordPolicyDemos(expert, recording, report);
  if (progress) progress->Finish(summary.stats.trajectories);
  cleanup.Keep();

  const trajlog::LogStats& s = summary.stats;
  std::printf("wrote %s: %llu %s %s demos by the %s expert, %llu bytes\n", flags.out.c_str(),
              static_cast<unsigned long long>(s.trajectories), summary.env.c_str(),
              summary.moves.c_str(), expert.c_str(),
              static_cast<unsigned long long>(summary.bytes));
  std::printf(
      "success rate %.4f (goal %llu, trap %llu, timeout %llu), mean actions %.2f, "
      "mean actions on success %.2f\n",
      s.success_rate(), static_cast<unsigned long long>(s.goals),
      static_cast<unsigned long long>(s.traps), static_cast<unsigned long long>(s.timeouts),
      s.mean_actions(), s.mean_success_actions());
  if (planner) {
    std::printf("layouts redrawn because the goal was out of reach: %llu\n",
                static_cast<unsigned long long>(summary.maps_redrawn));
  }
  if (summary.interrupted) {
    throw Interrupted("demos stopped by a signal after " + std::to_string(s.trajectories) + " of " +
                      std::to_string(flags.episodes) + " episodes; " + flags.out +
                      " is whole but partial (rilo log stat says so)");
  }
}

}  // namespace

void AddDemosCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("demos", "record expert demonstrations (states only)");
  auto flags = std::make_shared<DemosFlags>();
  AddGridFlags(cmd, &flags->grid, {kDoomEnv});
  AddDoomFlags(cmd, &flags->doom);
  cmd->add_option("--expert", flags->expert,
                  "the expert: planner (grids: optimal shortest paths), geodesic (doom-myway: "
                  "down the distance field to the vest), a trained run folder or policy.pb (its "
                  "env; a doom-myway one at its own spawn unless --spawn is given), or auto "
                  "(the env's scripted one)")
      ->capture_default_str();
  cmd->add_option("--episodes", flags->episodes, "episodes to record")
      ->check(UnsignedIn(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--seed", flags->seed, "random seed (maps and tie-breaking)")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  cmd->add_option("--out", flags->out, "trajectory log to create")->required();
  cmd->add_flag("--force", flags->force, "replace --out if it exists");
  cmd->add_flag("--quiet", flags->quiet, "no progress display");
  cmd->callback([flags] { RunDemos(*flags); });
}

}  // namespace rilo::cli
