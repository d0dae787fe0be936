// The discriminator's settings, apart from its LibTorch code so that configs, flags and
// validation need no torch headers. Thread safety: value types and pure functions.
#ifndef RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_CONFIG_H_
#define RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_CONFIG_H_

#include <cstdint>

#include "common/shard_pool.h"
#include "discriminator_service/imitation_reward.h"
#include "model/network_config.h"

namespace rilo::discriminator {

struct DiscriminatorConfig {
  ImitationMethod method = ImitationMethod::kAtd;
  Normalization normalization = Normalization::kFixed;
  PairOptions pairs;
  double learning_rate = 1e-4;  // Adam, the paper's
  int hidden = 256;             // D's MLP and pair layer width, the paper's
  // D's encoder sizes (its own weights; the policy's design). 8 channels, not the policy's 16,
  // by measurement (docs/imitation.md): D trains on the learner's and the expert's states, so
  // at 16 it was the slowest role (BM_Discriminator ratio 0.25-0.39); at 8 it runs 1.5-2.0x
  // faster and a knight ATD-SE learner reached about the same success (48.5% vs 55.9%, 9x9,
  // 300k env steps, one seed each).
  model::Encoder encoder = model::Encoder::kResidual;
  int conv_layers = 5;
  int channels = 8;
  int norm_groups = 4;
  model::Precision precision = model::Precision::kFloat32;
  // Learner episodes D trains on per update, drawn at random from the scored batch, against
  // as many expert demos; the other episodes are scored by a forward pass without gradients.
  // 0 trains on every scored episode (the paper's Algorithm 1). Every episode's reward comes
  // from the same D either way; what a smaller minibatch saves is the backward pass and the
  // expert encodings (docs/performance.md).
  int train_episodes = 0;
  // D trains on one batch of every train_every it is offered (the first, then every
  // train_every-th) and only scores the others, with its weights as they are. 1 trains on every
  // batch (the paper's Algorithm 1). Like train_episodes it saves the backward pass and the
  // expert encodings, but keeps each step's batch whole and takes fewer steps
  // (docs/performance.md measures both).
  int train_every = 1;
  // Threads of D's update: the batch's episodes split into shards of about equal state
  // counts, each encoded and back-propagated on its own copy of D, the gradients summed (as
  // the learner's compute_threads; the same update up to float rounding).
  int compute_threads = 1;
  uint64_t seed = 1;
};

// The most compute_threads accepted (the learner's bound too).
inline constexpr int kMaxComputeThreads = kMaxShards;

// The largest train_episodes accepted (the largest scored batch, runner's discriminator_batch).
inline constexpr int kMaxTrainEpisodes = 4096;

// The largest train_every accepted.
inline constexpr int kMaxTrainEvery = 1000;

// Throws InputError naming the field.
void ValidateDiscriminatorConfig(const DiscriminatorConfig& config);

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_CONFIG_H_
