#include "actor/evaluation.h"

#include <iterator>
#include <string>
#include <unordered_map>
#include <vector>

#include "actor/actor.h"
#include "actor/episode_quota.h"
#include "common/error.h"
#include "env/planner.h"

namespace rilo::actor {

namespace {

// A map's identity among the evaluated ones: its cells and the agent's start.
std::string MapKey(int width, int height, const std::string& cells, int start) {
  return std::to_string(width) + "x" + std::to_string(height) + ":" + std::to_string(start) + ":" +
         cells;
}

EvaluatedEpisode Episode(const Trajectory& t, env::GridMap map) {
  EvaluatedEpisode e;
  e.map = std::move(map);
  e.success = t.outcome() == OUTCOME_GOAL;
  e.steps = t.actions_size();
  e.outcome = t.outcome() == OUTCOME_GOAL   ? env::Outcome::kGoal
              : t.outcome() == OUTCOME_TRAP ? env::Outcome::kTrap
                                            : env::Outcome::kTimeout;
  e.positions.assign(t.positions().begin(), t.positions().end());
  e.poses.assign(t.poses().begin(), t.poses().end());
  return e;
}

}  // namespace

EvaluationResult Evaluate(const env::EnvConfig& env_config,
                          const model::PolicyNetworkConfig& network, const PolicyUpdate& weights,
                          const EvaluationConfig& config,
                          const std::function<void(uint64_t)>& progress,
                          std::vector<EvaluatedEpisode>* episodes) {
  const uint64_t wanted = config.maps ? config.maps->size() : config.episodes;
  // With given maps: the indices of each map not yet counted (a map may repeat); the actor
  // replays maps once all have started, and those replays are not counted.
  std::unordered_map<std::string, std::vector<size_t>> pending;
  std::vector<EvaluatedEpisode> by_map;
  if (config.maps) {
    for (size_t i = config.maps->size(); i-- > 0;) {
      const env::GridMap& map = (*config.maps)[i];
      pending[MapKey(map.width, map.height, env::EncodeCells(map), map.start)].push_back(i);
    }
    by_map.resize(config.maps->size());
  }
  ActorConfig actor_config;
  actor_config.env = env::WithReward(env_config, env::RewardKind::kSparse);
  const env::GridConfig* grid = env::GridOf(env_config);
  actor_config.num_envs = static_cast<int>(
      std::min<uint64_t>(static_cast<uint64_t>(config.num_envs), std::max<uint64_t>(wanted, 1)));
  actor_config.maps = config.maps;
  actor_config.epsilon = config.epsilon;
  actor_config.greedy = config.greedy;
  actor_config.seed = config.seed;
  actor_config.tau = config.tau;
  Actor actor(actor_config, network);
  actor.ApplyUpdate(weights);  // a fresh actor takes any version, 0 included

  if (config.expert_moves && !grid) {
    throw InputError(
        "evaluation: the share of moves outside an expert's move style is for "
        "grids; " +
        env::EnvName(env_config) + " has action spaces");
  }
  EvaluationResult result;
  uint64_t success_steps = 0;
  uint64_t all_steps = 0;
  uint64_t optimal_steps = 0;
  std::vector<TrajectoryMessage> finished;
  env::DistanceField distances;
  // Every environment plays its episodes to the end. Drawn maps: each environment's first
  // episodes count, as many as its share (episode_quota.h: the first to finish would favour
  // short episodes); given maps: each map's first play.
  EpisodeQuota quota(config.maps ? 0 : wanted, actor_config.num_envs);
  std::vector<int> finished_envs;
  while (result.episodes < wanted) {
    actor.Step(&finished, &finished_envs);
    for (size_t f = 0; f < finished.size(); ++f) {
      const TrajectoryMessage& m = finished[f];
      if (!config.maps && !quota.Take(finished_envs[f])) continue;
      const Trajectory& t = m.trajectory();
      const auto n = static_cast<uint64_t>(t.actions_size());
      const bool success = t.outcome() == OUTCOME_GOAL;
      if (!grid) {
        if (episodes != nullptr) episodes->push_back(Episode(t, env::GridMap()));
      } else if (config.maps) {
        const auto it = pending.find(
            MapKey(t.layout().width(), t.layout().height(), t.layout().cells(), t.positions(0)));
        if (it == pending.end() || it->second.empty()) continue;  // a replay
        const size_t index = it->second.back();
        it->second.pop_back();
        by_map[index] = Episode(t, (*config.maps)[index]);
      } else if (episodes != nullptr) {
        env::GridMap map =
            env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
        map.start = t.positions(0);
        episodes->push_back(Episode(t, std::move(map)));
      }
      ++result.episodes;
      all_steps += n;
      if (config.expert_moves) {
        for (int a : t.actions()) {
          result.moves_outside_expert +=
              !env::HasMove(*config.expert_moves, env::Moves(grid->moves)[a]);
        }
        result.moves += n;
      }
      if (success) {
        ++result.successes;
        success_steps += n;
        if (grid) {
          const env::GridMap map =
              env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
          env::ComputeDistances(map, env::MoveRulesOf(*grid), &distances);
          optimal_steps += distances.At(t.positions(0));
        }
      } else if (t.outcome() == OUTCOME_TRAP) {
        ++result.traps;
      } else {
        ++result.timeouts;
      }
    }
    finished.clear();
    finished_envs.clear();
    if (progress) progress(result.episodes);
  }
  if (result.episodes > 0) {
    result.mean_steps = static_cast<double>(all_steps) / static_cast<double>(result.episodes);
  }
  if (result.successes > 0) {
    result.mean_steps_on_success =
        static_cast<double>(success_steps) / static_cast<double>(result.successes);
    if (grid) {
      result.mean_optimal_steps =
          static_cast<double>(optimal_steps) / static_cast<double>(result.successes);
      result.steps_to_optimum = result.mean_steps_on_success / result.mean_optimal_steps;
    }
  }
  if (config.maps && episodes != nullptr) {
    episodes->insert(episodes->end(), std::make_move_iterator(by_map.begin()),
                     std::make_move_iterator(by_map.end()));
  }
  return result;
}

SameMapsComparison CompareOnSameMaps(const std::vector<EvaluatedEpisode>& a,
                                     const std::vector<EvaluatedEpisode>& b) {
  if (a.size() != b.size()) {
    throw InputError("compared evaluations differ in length: " + std::to_string(a.size()) +
                     " and " + std::to_string(b.size()) + " episodes");
  }
  SameMapsComparison c;
  uint64_t a_steps = 0;
  uint64_t b_steps = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].map.start != b[i].map.start || a[i].map.goal != b[i].map.goal ||
        !(a[i].map.traps == b[i].map.traps)) {
      throw InputError("compared evaluations played other maps at episode " + std::to_string(i));
    }
    ++c.maps;
    if (a[i].success && b[i].success) {
      ++c.both_solved;
      a_steps += static_cast<uint64_t>(a[i].steps);
      b_steps += static_cast<uint64_t>(b[i].steps);
    } else if (a[i].success) {
      ++c.only_a;
    } else if (b[i].success) {
      ++c.only_b;
    }
  }
  if (c.both_solved > 0) {
    c.a_mean_steps = static_cast<double>(a_steps) / static_cast<double>(c.both_solved);
    c.b_mean_steps = static_cast<double>(b_steps) / static_cast<double>(c.both_solved);
  }
  return c;
}

}  // namespace rilo::actor
