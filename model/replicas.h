// What a data-parallel update does with copies of a network (the learner's policy, the
// discriminator's D): before the shards' forward passes each copy takes the master's
// weights; after their backward passes the master's gradients become the sum of all. The two
// modules must be built from the same config (same parameters in the same order).
// Thread safety: neither module in use by another thread during a call.
#ifndef RILO_MODEL_REPLICAS_H_
#define RILO_MODEL_REPLICAS_H_

#include <torch/torch.h>

namespace rilo::model {

// Copies every parameter of `master` into `replica`.
void CopyParameters(const torch::nn::Module& master, torch::nn::Module& replica);

// Adds `replica`'s gradients to `master`'s (a master parameter without a gradient takes a
// copy of the replica's; a replica parameter without one adds nothing).
void AddGradients(const torch::nn::Module& replica, torch::nn::Module& master);

}  // namespace rilo::model

#endif  // RILO_MODEL_REPLICAS_H_
