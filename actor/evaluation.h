// Evaluation of a policy: play episodes with an Actor (no training) and measure what the
// paper reports: success rate, mean steps on success, those steps against the planner's
// optimum on the same maps, and the share of moves outside an expert's move set.
// Thread safety: one call per thread.
#ifndef RILO_ACTOR_EVALUATION_H_
#define RILO_ACTOR_EVALUATION_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "env/environment.h"
#include "env/grid_config.h"
#include "env/grid_map.h"
#include "env/move_style.h"
#include "env/registry/env_config.h"
#include "model/network_config.h"
#include "rilo/messages.pb.h"

namespace rilo::actor {

struct EvaluationConfig {
  uint64_t episodes = 1000;
  uint64_t seed = 12345;  // evaluation maps, independent of training seeds
  bool greedy = false;    // argmax actions instead of samples
  double epsilon = 0.0;   // exploration during evaluation
  int num_envs = 64;
  // The tau input of every episode: 1 = imitating (how a run without self-exploration
  // trained), 0 = free of imitation (a self-exploring policy's env-reward mode).
  bool tau = true;
  std::optional<env::MoveStyle> expert_moves;  // for the share of moves outside its set
  // When set, each of these maps is played once (agent at map.start) and `episodes` is
  // ignored: how two policies are compared on the same maps.
  std::shared_ptr<const std::vector<env::GridMap>> maps;
};

// One evaluated episode: its map (start included), how it ended, its actions, and the cells
// the agent stood on (the start first); for doom-myway no map or cells but the poses.
struct EvaluatedEpisode {
  env::GridMap map;
  bool success = false;
  int steps = 0;
  env::Outcome outcome = env::Outcome::kRunning;
  std::vector<int> positions;
  std::vector<float> poses;  // doom-myway: (x, y, angle) per state
};

struct EvaluationResult {
  uint64_t episodes = 0;
  uint64_t successes = 0;
  uint64_t traps = 0;
  uint64_t timeouts = 0;
  double mean_steps_on_success = 0;
  // Over every episode, a failure counting the actions it took (a timeout: the limit): the
  // paper's "steps to the vest" on ViZDoom.
  double mean_steps = 0;
  double mean_optimal_steps = 0;  // the planner's, on the successful episodes' maps
  double steps_to_optimum = 0;    // ratio of the two
  uint64_t moves = 0;
  uint64_t moves_outside_expert = 0;
  double success_rate() const {
    return episodes ? static_cast<double>(successes) / static_cast<double>(episodes) : 0.0;
  }
  double outside_expert_share() const {
    return moves ? static_cast<double>(moves_outside_expert) / static_cast<double>(moves) : 0.0;
  }
};

// Plays `config.episodes` episodes of `env` (each environment its first ones, an equal share:
// episode_quota.h) or each of `config.maps` once, with the given weights; `progress` (may be
// empty) gets the count of finished episodes after every batched step. `episodes` (may be null)
// gets every counted episode: in the order of `config.maps` where given, else in the order they
// finished. Throws InputError when the weights do not fit the network or a map does not fit the
// env.
EvaluationResult Evaluate(const env::EnvConfig& env, const model::PolicyNetworkConfig& network,
                          const PolicyUpdate& weights, const EvaluationConfig& config,
                          const std::function<void(uint64_t)>& progress = {},
                          std::vector<EvaluatedEpisode>* episodes = nullptr);

// Two evaluations on the same maps, episode by episode (a and b in the same order, as
// Evaluate gives them with b's `maps` taken from a): the episodes both solved, and their mean
// steps there. The fair comparison of a learner's paths with its expert's.
struct SameMapsComparison {
  uint64_t maps = 0;
  uint64_t both_solved = 0;
  uint64_t only_a = 0;
  uint64_t only_b = 0;
  double a_mean_steps = 0;  // on the maps both solved
  double b_mean_steps = 0;
};
SameMapsComparison CompareOnSameMaps(const std::vector<EvaluatedEpisode>& a,
                                     const std::vector<EvaluatedEpisode>& b);

}  // namespace rilo::actor

#endif  // RILO_ACTOR_EVALUATION_H_
