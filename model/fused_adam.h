// torch::optim::Adam with its update done in one pass over each parameter. LibTorch's Adam
// runs about ten whole-tensor ops per parameter per step (two moments, a square root, a
// division, bias corrections), each reading and writing the tensor again; for the
// discriminator, whose steps come every 16 episodes, that was 11-14% of a step
// (docs/performance.md). The state (exp_avg, exp_avg_sq, step) is LibTorch's own
// AdamParamState under LibTorch's keys, so checkpoints are the same bytes as before and load
// into either class. Only what rilo uses is fused: weight_decay 0 and no amsgrad; other
// options, and tensors that are not contiguous fp32, take LibTorch's own update.
// Thread safety: as torch::optim::Adam (one thread at a time).
#ifndef RILO_MODEL_FUSED_ADAM_H_
#define RILO_MODEL_FUSED_ADAM_H_

#include <torch/optim/adam.h>

namespace rilo::model {

class FusedAdam : public torch::optim::Adam {
 public:
  using torch::optim::Adam::Adam;
  torch::Tensor step(LossClosure closure = nullptr) override;
};

}  // namespace rilo::model

#endif  // RILO_MODEL_FUSED_ADAM_H_
