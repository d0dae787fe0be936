// The learner role: A2C updates on batches of finished episodes. Each batch is rebuilt into
// padded [T, B] tensors from the logged layout and positions (env::GridObservationEncoder,
// the same code the actors observed with), corrected for policy lag with V-trace using the
// behaviour log-probabilities the actors sent, and applied with Adam and gradient clipping.
// It keeps the success-rate moving average v and publishes it with the weights.
// Thread safety: a Learner is used by one thread.
#ifndef RILO_LEARNER_LEARNER_H_
#define RILO_LEARNER_LEARNER_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/shard_pool.h"
#include "env/registry/env_config.h"
#include "model/network_config.h"
#include "rilo/messages.pb.h"

namespace rilo::learner {

struct LearnerConfig {
  double gamma = 0.9;
  // Adam's learning rate, moving linearly to learning_rate_end over learning_rate_decay_steps
  // env steps (0: constant).
  double learning_rate = 3e-4;
  double learning_rate_end = 3e-4;
  uint64_t learning_rate_decay_steps = 0;
  double value_coef = 0.25;
  // The entropy bonus, scheduled the same way.
  double entropy_coef = 0.01;
  double entropy_coef_end = 0.01;
  uint64_t entropy_decay_steps = 0;
  double huber_delta = 1.0;
  // V-trace: lambda of the trace, and the truncation of the importance ratios.
  double trace_lambda = 0.95;
  double rho_bar = 1.0;
  double c_bar = 1.0;
  // Value targets are clipped to +-value_clip: true discounted returns lie within about
  // +-1.3 here, and an unclipped target let the critic run away in our prototype.
  double value_clip = 2.0;
  double grad_clip = 0.5;
  bool normalize_advantages = true;
  // The actors' epsilon, for the behaviour log-probability of the policy gradient.
  double epsilon = 0.05;
  // v <- v + success_rate_step * (success - v) per episode.
  double success_rate_step = 0.01;
  // The reward learned from: env_reward_weight * r_env + imitation_weight * tau * r_imt, the
  // paper's r_env + lambda * tau * r_imt with lambda = imitation_weight = 1. r_imt comes with
  // the trajectory from the discriminator (none: 0); env_reward_weight 0 is pure imitation.
  double env_reward_weight = 1.0;
  double imitation_weight = 1.0;
  // Threads an update computes on: the batch's episodes are split into this many shards of
  // about equal state counts, each run forward and backward on its own copy of the network,
  // and the gradients summed (the whole batch's gradient up to float rounding). 1: the update
  // runs on the calling thread alone.
  int compute_threads = 1;
  // Pieces the batch's episodes are split into, each with its own copy of the network, taken
  // by whichever of the compute threads is free (common/shard_pool.h RunQueue); 0: one per
  // thread. More pieces than threads let a thread whose core is busy with other work (the
  // actor's) take fewer; smaller pieces make each convolution's batch smaller. A setting of
  // speed only: the summed gradient is the batch's up to float rounding.
  int update_pieces = 0;
  // Actions per optimizer step along each episode (0: the whole episode, one step per batch).
  // With n > 0 an update walks the batch's episodes n actions at a time, as A3C's rollouts
  // do (Pathak et al.: 20): each window is one Adam step, V-trace bootstrapped from V of the
  // state after it where the episode goes on, the LSTM state carried from the window before
  // (truncated backpropagation through time). An update still advances version by one.
  int unroll_length = 0;
};

inline constexpr int kMaxComputeThreads = kMaxShards;

void ValidateLearnerConfig(const LearnerConfig& config);

struct UpdateMetrics {
  int64_t version = 0;
  int64_t episodes = 0;
  int64_t states = 0;
  double success = 0;      // share of this batch's episodes that reached the goal
  double v = 0;            // the moving average after this batch
  double mean_length = 0;  // actions per episode
  double mean_return = 0;  // undiscounted env reward per episode
  double tau_rate = 0;     // share of episodes with tau = 1 (scored by the discriminator)
  // Undiscounted r_imt per tau = 1 episode that carried imitation rewards (0 when none did).
  double mean_imitation_return = 0;
  double policy_loss = 0;
  double value_loss = 0;
  double entropy = 0;           // the three: means over the batch's states
  double grad_norm = 0;         // before clipping; the mean over the update's optimizer steps
  int64_t optimizer_steps = 0;  // 1, or the windows of an unrolled update
  double learning_rate = 0;     // as scheduled for this update
  double entropy_coef = 0;
  double policy_lag = 0;  // mean (current version - acting version) over episodes
  int64_t max_policy_lag = 0;
  // The largest |log pi(a|s) - log mu(a|s)| over the batch's states, before the update: the
  // learner's own probability of each logged action (the epsilon mix included) against the
  // acting one the actor sent. 0 up to float rounding where every episode was acted with the
  // learner's current weights, whatever the head: a difference there means the learner did
  // not rebuild what the actor saw (observation, LSTM state, action index).
  double max_abs_log_ratio = 0;
};

class Learner {
 public:
  Learner(const env::EnvConfig& env, const model::PolicyNetworkConfig& network,
          const LearnerConfig& config, uint64_t seed);
  ~Learner();
  Learner(const Learner&) = delete;
  Learner& operator=(const Learner&) = delete;

  // Throws InputError saying why a trajectory cannot be learned from: lengths that do not
  // agree, another map size, bad cells, positions or actions out of range, NaN.
  void CheckTrajectory(const TrajectoryMessage& message) const;

  // One update from a batch of finished episodes, each passing CheckTrajectory (else
  // InputError and no update): one optimizer step, or one per unroll_length window.
  UpdateMetrics Update(const std::vector<TrajectoryMessage>& batch);

  // The current weights, version and v.
  void MakePolicyUpdate(PolicyUpdate* update) const;

  // Everything an exact resume needs: policy, Adam state, version, v, plus the caller's
  // counters, as one LibTorch archive.
  std::string SaveCheckpoint(const std::map<std::string, int64_t>& counters) const;
  // Restores a SaveCheckpoint archive and returns its counters. Throws InputError when the
  // bytes are damaged or come from a network of another shape; the learner is then unusable
  // only if the failure happened midway, so callers load into a fresh learner.
  std::map<std::string, int64_t> LoadCheckpoint(const std::string& bytes);

  int64_t version() const { return version_; }
  double success_rate() const { return v_; }
  // Env steps (states) learned from so far; drives the schedules.
  uint64_t learned_steps() const { return learned_steps_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LearnerConfig config_;
  int64_t version_ = 0;
  double v_ = 0.0;
  uint64_t learned_steps_ = 0;
};

}  // namespace rilo::learner

#endif  // RILO_LEARNER_LEARNER_H_
