// The policy network of the paper (appendix B): a convolutional state encoder with residual
// connections, flattened and joined with the extra features, then a feed-forward (grid-f) or
// LSTM (grid-p) head giving k action logits and one value. For doom-myway the encoder is
// Pathak et al.'s (Encoder::kPixels; with conv_layers 4, channels 32 and an LSTM of 256, their
// A3C network, the tau bit joined to the encoding). Used by actors for batched
// inference and by the learner for training; both build it from the same config.
// Thread safety: a module is used by one thread at a time (actors keep their own copy).
#ifndef RILO_MODEL_POLICY_NETWORK_H_
#define RILO_MODEL_POLICY_NETWORK_H_

#include <torch/torch.h>

#include <vector>

#include "model/network_config.h"
#include "model/state_encoder.h"

namespace rilo::model {

// LSTM state of a batch: h and c, each [batch, hidden]. Undefined tensors for the
// feed-forward head.
struct RecurrentState {
  torch::Tensor h;
  torch::Tensor c;
};

struct PolicyOutput {
  torch::Tensor logits;  // [..., num_actions]
  torch::Tensor values;  // [...]
};

class PolicyNetworkImpl : public torch::nn::Module {
 public:
  explicit PolicyNetworkImpl(const PolicyNetworkConfig& config);

  // One step for a batch. maps: MapShape(config, B) (grids [B, H, W] in the paper's
  // encoding); features: [B, F].
  // `state` (LSTM head only) is read and replaced by the next state; pass a zero state
  // (InitialState) at episode starts.
  PolicyOutput Step(const torch::Tensor& maps, const torch::Tensor& features,
                    RecurrentState* state);

  // A batch of sequences: maps [T, MapShape(config, B)...], features [T, B, F]; outputs
  // [T, B, ...]. Without `state` the LSTM starts from zeros for every sequence (a sequence is
  // one episode); with it (LSTM head) it starts from *state and leaves there the state after
  // the last step, so that a long episode can be run in pieces.
  PolicyOutput Sequence(const torch::Tensor& maps, const torch::Tensor& features,
                        RecurrentState* state = nullptr);

  RecurrentState InitialState(int64_t batch) const;
  const PolicyNetworkConfig& config() const { return config_; }

  // The state encoding: [N, H, W] maps and [N, F] features to [N, encoding_size()].
  torch::Tensor Encode(const torch::Tensor& maps, const torch::Tensor& features);
  int64_t encoding_size() const;

 private:
  PolicyNetworkConfig config_;
  StateEncoder encoder_;               // registers conv0, conv1, ..., norm1, ... here
  torch::nn::Linear hidden_{nullptr};  // feed-forward head
  torch::nn::LSTMCell lstm_{nullptr};  // recurrent head
  torch::nn::Linear policy_{nullptr};
  torch::nn::Linear value_{nullptr};
};
TORCH_MODULE(PolicyNetwork);

// Multiply-adds of one Step for one state (for GFLOP/s figures: 2 FLOPs each).
int64_t MultiplyAddsPerState(const PolicyNetworkConfig& config);

}  // namespace rilo::model

#endif  // RILO_MODEL_POLICY_NETWORK_H_
