// The discriminator D(s_i, s_j) of the paper (appendix B): each state through the state
// encoder (the policy's design, its own weights) and a 2-layer MLP of `hidden` units with
// ReLU; the difference of the two embeddings through FC `hidden` + ReLU and FC 1; a sigmoid of
// that logit is the probability that the pair comes from the expert. States are embedded once
// and pairs are formed from the embeddings by index, so ATD's m^2 pairs cost m encodings.
// SSD's zero state is the zero embedding. Thread safety: one thread at a time.
#ifndef RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_NETWORK_H_
#define RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_NETWORK_H_

#include <torch/torch.h>

#include "model/state_encoder.h"

namespace rilo::discriminator {

struct DiscriminatorNetworkConfig {
  model::StateEncoderConfig encoder;  // num_features: (x, y); D never sees tau
  int hidden = 256;                   // the paper's 256
};

class DiscriminatorNetworkImpl : public torch::nn::Module {
 public:
  explicit DiscriminatorNetworkImpl(const DiscriminatorNetworkConfig& config);

  // maps [N, H, W], features [N, F] -> embeddings [N, hidden].
  torch::Tensor Embed(const torch::Tensor& maps, const torch::Tensor& features);
  // Logits of D for pairs (first[k], second[k]) of rows of `embeddings` [N, hidden]; an
  // index of -1 (kZeroState) stands for the zero embedding. first, second: int64 [P].
  torch::Tensor PairLogits(const torch::Tensor& embeddings, const torch::Tensor& first,
                           const torch::Tensor& second);

  const DiscriminatorNetworkConfig& config() const { return config_; }

 private:
  DiscriminatorNetworkConfig config_;
  model::StateEncoder encoder_;
  torch::nn::Linear embed1_{nullptr};
  torch::nn::Linear embed2_{nullptr};
  torch::nn::Linear pair1_{nullptr};
  torch::nn::Linear pair2_{nullptr};
};
TORCH_MODULE(DiscriminatorNetwork);

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_NETWORK_H_
