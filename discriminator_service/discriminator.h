// The discriminator role's core, without sockets: it holds the expert demos (states only), and
// for a batch of learner trajectories scores the tau = 1 ones with D, attaches their
// normalized imitation rewards, and takes one Adam step of D on expert pairs (label 1) against
// the same batch's learner pairs (label 0), as the paper's Algorithm 1 does: the rewards come
// from D before its update. With train_episodes set, the step uses a random minibatch of the
// batch's learner episodes (and as many expert demos) instead; with train_every set, D trains
// on one batch of every train_every and only scores the others. tau = 0 trajectories pass
// through untouched. The update runs on config.compute_threads threads (the batch in shards,
// each on its own copy of D, the gradients summed).
// Thread safety: one calling thread at a time.
#ifndef RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_H_
#define RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/rng.h"
#include "discriminator_service/discriminator_config.h"
#include "discriminator_service/imitation_reward.h"
#include "env/registry/env_config.h"
#include "model/state_encoder.h"
#include "rilo/messages.pb.h"
#include "rilo/trajectory.pb.h"

namespace rilo::discriminator {

struct ScoreMetrics {
  int64_t scored = 0;           // tau = 1 trajectories scored
  int64_t passed = 0;           // tau = 0 trajectories passed through
  int64_t trained = 0;          // scored trajectories D trained on (train_episodes)
  double loss = 0;              // BCE of this update
  double expert_accuracy = 0;   // share of expert pairs with D > 0.5
  double learner_accuracy = 0;  // share of scored learner pairs with D < 0.5
  double mean_mu = 0;           // mu_t over the scored steps
  double stddev_mu = 0;
  double imitation_reward = 0;  // mean r_imt summed per scored episode
  double offset = 0;            // what normalization subtracted
};

// Loads the demos of a trajectory log for `env`: refuses a log of another environment or map
// size (InputError naming both). Returns at least one trajectory with at least one action.
std::vector<Trajectory> LoadExpertDemos(const std::string& path, const env::EnvConfig& env);

class Discriminator {
 public:
  Discriminator(const env::EnvConfig& env, const DiscriminatorConfig& config,
                std::vector<Trajectory> expert_demos);
  ~Discriminator();
  Discriminator(const Discriminator&) = delete;
  Discriminator& operator=(const Discriminator&) = delete;

  // Throws InputError naming the problem when `t` cannot be scored: a layout of another map
  // size, no states, a state off the map.
  void CheckTrajectory(const Trajectory& t) const;

  // Scores and trains on `batch` in place (see the top of this file). Throws InputError (and
  // changes nothing) when a tau = 1 member fails CheckTrajectory.
  ScoreMetrics ScoreAndTrain(std::vector<TrajectoryMessage>* batch);
  // The two halves apart, for scorers that hold a copy of D (scorer_service.h): Score
  // attaches the rewards and leaves D as it is; Train takes the step on the batch's learner
  // episodes (train_episodes of them at random when set) and attaches nothing (metrics.scored
  // stays 0; the other figures are of the trained episodes). Same errors as ScoreAndTrain.
  ScoreMetrics Score(std::vector<TrajectoryMessage>* batch);
  ScoreMetrics Train(std::vector<TrajectoryMessage>* batch);

  // A discriminator without demos that can only Score, with weights from ApplyUpdate.
  static std::unique_ptr<Discriminator> ForScoring(const env::EnvConfig& env,
                                                   const DiscriminatorConfig& config);
  // D's weights, versioned by its update count; ApplyUpdate takes them (and the version) and
  // throws InputError, changing nothing, for weights of another shape, NaN, or a negative
  // version.
  void WriteUpdate(DiscriminatorUpdate* update) const;
  void ApplyUpdate(const DiscriminatorUpdate& update);

  // D's probabilities for the method's pairs of one trajectory's states, without training
  // (for tests and evaluation). Pairs are drawn from `rng`.
  std::vector<double> PairProbabilities(const Trajectory& trajectory, Rng& rng);

  // D, its Adam state and the pair RNG; LoadCheckpoint throws InputError when the checkpoint
  // is damaged or of another shape.
  std::string SaveCheckpoint() const;
  void LoadCheckpoint(const std::string& bytes);

  int64_t updates() const { return updates_; }
  // Batches offered to train on so far (ScoreAndTrain and Train calls that held a learner
  // episode), whether or not train_every let D step on them.
  int64_t offered() const { return offered_; }
  const DiscriminatorConfig& config() const { return config_; }

 private:
  struct ScoringOnly {};
  Discriminator(const env::EnvConfig& env, const DiscriminatorConfig& config, ScoringOnly);
  ScoreMetrics Update(std::vector<TrajectoryMessage>* batch, bool score, bool train);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  DiscriminatorConfig config_;
  std::vector<Trajectory> demos_;
  Rng rng_;
  int64_t updates_ = 0;
  int64_t offered_ = 0;  // batches offered to train on (ScoreAndTrain, Train), for train_every
};

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_H_
