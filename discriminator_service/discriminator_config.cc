#include "discriminator_service/discriminator_config.h"

#include <cmath>
#include <string>

#include "common/error.h"

namespace rilo::discriminator {

void ValidateDiscriminatorConfig(const DiscriminatorConfig& config) {
  ValidatePairOptions(config.pairs);
  if (!(config.learning_rate > 0.0) || !std::isfinite(config.learning_rate)) {
    throw InputError("discriminator learning_rate = " + std::to_string(config.learning_rate) +
                     " is invalid; accepted: a positive number (the paper uses 1e-4)");
  }
  // The policy network's bounds (model/network_config.cc): beyond them D would not fit in
  // memory, and an allocation failure is no message for a user.
  if (config.hidden < 1 || config.hidden > 8192 || config.channels < 1 || config.channels > 1024 ||
      config.conv_layers < 1 || config.conv_layers > 32) {
    throw InputError("discriminator sizes (hidden " + std::to_string(config.hidden) +
                     ", channels " + std::to_string(config.channels) + ", conv_layers " +
                     std::to_string(config.conv_layers) +
                     ") are invalid; accepted: hidden 1 to 8192, channels 1 to 1024, conv_layers "
                     "1 to 32");
  }
  if (config.train_episodes < 0 || config.train_episodes > kMaxTrainEpisodes) {
    throw InputError("discriminator train_episodes = " + std::to_string(config.train_episodes) +
                     " is invalid; accepted: 0 (every scored episode, the paper's) to " +
                     std::to_string(kMaxTrainEpisodes));
  }
  if (config.train_every < 1 || config.train_every > kMaxTrainEvery) {
    throw InputError("discriminator train_every = " + std::to_string(config.train_every) +
                     " is invalid; accepted: 1 (every batch, the paper's) to " +
                     std::to_string(kMaxTrainEvery));
  }
  if (config.compute_threads < 1 || config.compute_threads > kMaxComputeThreads) {
    throw InputError("discriminator compute_threads = " + std::to_string(config.compute_threads) +
                     " is invalid; accepted: 1 to " + std::to_string(kMaxComputeThreads));
  }
  if (config.norm_groups < 0 || (config.norm_groups > 0 && config.channels % config.norm_groups)) {
    throw InputError("discriminator norm_groups = " + std::to_string(config.norm_groups) +
                     " is invalid; accepted: 0 or a divisor of channels (" +
                     std::to_string(config.channels) + ")");
  }
}

}  // namespace rilo::discriminator
