#include "actor/evaluation.h"

#include <vector>

#include "actor/actor.h"
#include "env/planner.h"

namespace rilo::actor {

EvaluationResult Evaluate(const env::GridConfig& env_config,
                          const model::PolicyNetworkConfig& network, const PolicyUpdate& weights,
                          const EvaluationConfig& config,
                          const std::function<void(uint64_t)>& progress) {
  ActorConfig actor_config;
  actor_config.env = env_config;
  actor_config.env.reward = env::RewardKind::kSparse;
  actor_config.num_envs = static_cast<int>(std::min<uint64_t>(
      static_cast<uint64_t>(config.num_envs), std::max<uint64_t>(config.episodes, 1)));
  actor_config.epsilon = config.epsilon;
  actor_config.greedy = config.greedy;
  actor_config.seed = config.seed;
  actor_config.tau = config.tau;
  Actor actor(actor_config, network);
  actor.ApplyUpdate(weights);  // a fresh actor takes any version, 0 included

  const env::MoveStyle moves = env_config.moves;
  EvaluationResult result;
  uint64_t success_steps = 0;
  uint64_t optimal_steps = 0;
  std::vector<TrajectoryMessage> finished;
  env::DistanceField distances;
  // Every environment plays its episodes to the end; the first `episodes` finished count.
  while (result.episodes < config.episodes) {
    actor.Step(&finished);
    for (const TrajectoryMessage& m : finished) {
      if (result.episodes == config.episodes) break;
      const Trajectory& t = m.trajectory();
      ++result.episodes;
      const auto n = static_cast<uint64_t>(t.actions_size());
      if (config.expert_moves) {
        for (int a : t.actions()) {
          result.moves_outside_expert += !env::HasMove(*config.expert_moves, env::Moves(moves)[a]);
        }
        result.moves += n;
      }
      if (t.outcome() == OUTCOME_GOAL) {
        ++result.successes;
        success_steps += n;
        const env::GridMap map =
            env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
        env::ComputeDistances(map, env::MoveRulesOf(env_config), &distances);
        optimal_steps += distances.At(t.positions(0));
      } else if (t.outcome() == OUTCOME_TRAP) {
        ++result.traps;
      } else {
        ++result.timeouts;
      }
    }
    finished.clear();
    if (progress) progress(result.episodes);
  }
  if (result.successes > 0) {
    result.mean_steps_on_success =
        static_cast<double>(success_steps) / static_cast<double>(result.successes);
    result.mean_optimal_steps =
        static_cast<double>(optimal_steps) / static_cast<double>(result.successes);
    result.steps_to_optimum = result.mean_steps_on_success / result.mean_optimal_steps;
  }
  return result;
}

}  // namespace rilo::actor
