// The actor role: a batch of environments stepped together, one batched forward of its own
// copy of the policy per step, epsilon-greedy exploration on top of sampling, the LSTM state
// carried per environment and reset at episode starts, and every finished episode emitted as
// one TrajectoryMessage stamped (actor id, incarnation, sequence number, policy version).
// Weights arrive as PolicyUpdate messages between steps; an older version is never applied.
// Until the first one arrives the actor holds its own initial weights as version -1.
// Thread safety: an Actor is used by one thread.
#ifndef RILO_ACTOR_ACTOR_H_
#define RILO_ACTOR_ACTOR_H_

#include <memory>
#include <vector>

#include "common/rng.h"
#include "env/environment.h"
#include "env/grid_map.h"
#include "env/registry/env_config.h"
#include "model/network_config.h"
#include "rilo/messages.pb.h"

namespace rilo::actor {

struct ActorConfig {
  env::EnvConfig env;
  int num_envs = 64;
  // Chance of a uniformly random action instead of a sample from the policy (paper: 0.05).
  double epsilon = 0.05;
  // Take the most probable action instead of a sample (evaluation).
  bool greedy = false;
  // Self-exploration: each episode's tau ~ Bernoulli(1 - v); otherwise every episode has
  // tau = `tau` (1 in training; evaluation sets 0 to see a self-exploring policy's own mode).
  bool self_explore = false;
  bool tau = true;
  int actor_id = 0;
  uint64_t seed = 1;
  // When set, episodes are played on these maps (agent at map.start) instead of drawn ones:
  // the k-th episode the actor starts plays maps[k % size], so each is played before any is
  // played again. For evaluating two policies on the same maps. Grids only.
  std::shared_ptr<const std::vector<env::GridMap>> maps;
};

// Throws InputError naming the field.
void ValidateActorConfig(const ActorConfig& config);

// The network config an actor's observations call for: `sizes` with the observation's shape
// and planes, the features (the environment's and tau), the actions, and the encoder the
// environment's observations take (pixels for doom-myway).
model::PolicyNetworkConfig NetworkConfigFor(const env::EnvConfig& env,
                                            model::PolicyNetworkConfig sizes);

class Actor {
 public:
  Actor(const ActorConfig& config, const model::PolicyNetworkConfig& network);
  ~Actor();
  Actor(const Actor&) = delete;
  Actor& operator=(const Actor&) = delete;

  // Applies weights newer than the current ones; returns false (and changes nothing) for an
  // older or equal version. Episodes that have taken no action yet are restamped with the new
  // version (and, when self-exploring, draw tau again from the new v). Throws InputError for
  // weights that do not fit the network.
  bool ApplyUpdate(const PolicyUpdate& update);

  // Steps every environment once; episodes that finish are appended to `finished` and, when
  // `finished_envs` is given, the index of the environment that played each to it.
  void Step(std::vector<TrajectoryMessage>* finished, std::vector<int>* finished_envs = nullptr);

  // -1 until the first update is applied.
  int64_t policy_version() const { return version_; }
  int actor_id() const { return config_.actor_id; }
  // This life's random id and the sequence number of the next episode it finishes (= the
  // episodes it has finished so far).
  uint64_t incarnation() const { return incarnation_; }
  uint64_t next_sequence() const { return sequence_; }
  // The success-rate moving average v the learner sent last.
  float success_rate() const { return success_rate_; }
  uint64_t env_steps() const { return env_steps_; }

 private:
  struct Impl;  // keeps LibTorch out of this header
  void StartEpisode(int i);
  void DrawTau(int i);

  ActorConfig config_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::unique_ptr<env::Environment>> envs_;
  std::vector<TrajectoryMessage> running_;
  Rng rng_;
  uint64_t incarnation_;
  uint64_t sequence_ = 0;
  int64_t version_ = -1;
  float success_rate_ = 0.0f;
  uint64_t env_steps_ = 0;
  uint64_t episodes_started_ = 0;
};

}  // namespace rilo::actor

#endif  // RILO_ACTOR_ACTOR_H_
