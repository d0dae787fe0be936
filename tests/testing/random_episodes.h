// Episodes of a uniformly random policy in any environment, as learner messages: what tests
// and benchmarks feed the learner and the discriminator. Header-only test support.
#ifndef RILO_TESTS_TESTING_RANDOM_EPISODES_H_
#define RILO_TESTS_TESTING_RANDOM_EPISODES_H_

#include <climits>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/rng.h"
#include "env/registry/env_config.h"
#include "rilo/messages.pb.h"
#include "trajectory_log/state_record.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::testing {

struct RandomEpisodeOptions {
  bool tau = true;
  // Cut an episode after this many actions (outcome RUNNING); INT_MAX: play it to its end.
  int max_length = INT_MAX;
  // Also each action's behaviour log-probability, -log(actions), as an actor sends it.
  bool behaviour_log_probs = false;
};

inline std::vector<TrajectoryMessage> RandomEpisodes(const env::EnvConfig& config, int episodes,
                                                     uint64_t seed,
                                                     const RandomEpisodeOptions& options = {}) {
  const std::unique_ptr<env::Environment> world = env::MakeEnvironment(config, seed);
  Rng rng(seed);
  const float log_p = -std::log(static_cast<float>(world->num_actions()));
  std::vector<TrajectoryMessage> out;
  for (int e = 0; e < episodes; ++e) {
    world->Reset();
    TrajectoryMessage m;
    Trajectory* t = m.mutable_trajectory();
    trajlog::RecordEpisodeStart(*world, t);
    t->set_tau(options.tau);
    env::StepResult r;
    for (int s = 0; s < options.max_length && !r.done(); ++s) {
      const int action = static_cast<int>(rng.Uniform(static_cast<uint32_t>(world->num_actions())));
      r = world->Step(action);
      trajlog::RecordCurrentState(*world, t);
      t->add_actions(action);
      t->add_rewards(r.reward);
      if (options.behaviour_log_probs) m.add_behaviour_log_probs(log_p);
    }
    t->set_outcome(trajlog::ToProtoOutcome(r.outcome));
    out.push_back(m);
  }
  return out;
}

}  // namespace rilo::testing

#endif  // RILO_TESTS_TESTING_RANDOM_EPISODES_H_
