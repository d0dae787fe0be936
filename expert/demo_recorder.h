// Records expert demonstrations as trajectory logs of states only: the input of imitation.
// The scripted experts here: for grids the shortest-path planner (optimal, ties broken at
// random), for doom-myway the geodesic agent (env/doom/geodesic_agent.h: it turns toward and
// walks down the distance field to the vest). Trained policies are in policy_demos.h.
// Thread safety: one call per thread.
#ifndef RILO_EXPERT_DEMO_RECORDER_H_
#define RILO_EXPERT_DEMO_RECORDER_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "env/registry/env_config.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::expert {

struct DemoRecording {
  env::EnvConfig env;
  uint64_t episodes = 10000;
  uint64_t seed = 1;
  std::string out;         // the log file to create
  bool overwrite = false;  // replace an existing file
  std::string producer = "rilo demos --expert planner";
  // Set (from a signal handler or another thread) to stop after the episode in progress: the
  // log is closed whole, with fewer trajectories than its header requested.
  const std::atomic<bool>* stop = nullptr;
  // A trained doom-myway expert's episodes start here instead of at the spawn it trained on
  // (unset: its own). The scripted experts take theirs from `env`.
  std::optional<env::doom::SpawnRule> policy_spawn;
};

struct DemoSummary {
  std::string env;  // what the demos were recorded in
  std::string moves;
  trajlog::LogStats stats;
  uint64_t bytes = 0;
  uint64_t maps_redrawn = 0;  // layouts drawn again because the goal was out of reach
  bool interrupted = false;   // `stop` ended it before `episodes` were written
};

// Plays `episodes` planner episodes (a grid's) and writes them to `out`. `progress` (may be
// empty) is called after every episode with the count done. Throws InputError / IoError.
DemoSummary RecordPlannerDemos(const DemoRecording& recording,
                               const std::function<void(uint64_t)>& progress = {});
// The same with the geodesic agent in doom-myway (its env reward: sparse).
DemoSummary RecordGeodesicDemos(const DemoRecording& recording,
                                const std::function<void(uint64_t)>& progress = {});

}  // namespace rilo::expert

#endif  // RILO_EXPERT_DEMO_RECORDER_H_
