#include "discriminator_service/discriminator_network.h"

#include "common/check.h"
#include "common/error.h"

namespace rilo::discriminator {
namespace nn = torch::nn;

DiscriminatorNetworkImpl::DiscriminatorNetworkImpl(const DiscriminatorNetworkConfig& config)
    : config_(config) {
  if (config_.hidden < 1) {
    throw InputError("discriminator hidden = " + std::to_string(config_.hidden) +
                     " is invalid; accepted: at least 1 (the paper uses 256)");
  }
  encoder_ = model::StateEncoder(*this, config_.encoder);
  embed1_ = register_module("embed1", nn::Linear(encoder_.output_size(), config_.hidden));
  embed2_ = register_module("embed2", nn::Linear(config_.hidden, config_.hidden));
  pair1_ = register_module("pair1", nn::Linear(config_.hidden, config_.hidden));
  pair2_ = register_module("pair2", nn::Linear(config_.hidden, 1));
}

torch::Tensor DiscriminatorNetworkImpl::Embed(const torch::Tensor& maps,
                                              const torch::Tensor& features) {
  const torch::Tensor e = encoder_.Forward(maps, features);
  return torch::relu(embed2_->forward(torch::relu(embed1_->forward(e))));
}

torch::Tensor DiscriminatorNetworkImpl::PairLogits(const torch::Tensor& embeddings,
                                                   const torch::Tensor& first,
                                                   const torch::Tensor& second) {
  RILO_CHECK_EQ(embeddings.dim(), 2);
  RILO_CHECK_EQ(first.numel(), second.numel());
  // pair1 is affine, so pair1(e_i - e_j) = W e_i - W e_j + b: W is applied once per state
  // and each pair costs a subtraction, not a hidden x hidden product. ATD has m^2 pairs for
  // m states, so this is most of its pair cost.
  const torch::Tensor projected =
      torch::nn::functional::linear(embeddings, pair1_->weight);  // [N, hidden], no bias
  // Row N is the zero embedding's projection (W 0 = 0); -1 indexes it.
  const int64_t n = projected.size(0);
  const torch::Tensor padded = torch::cat({projected, torch::zeros({1, projected.size(1)})}, 0);
  const auto row = [n](const torch::Tensor& index) { return index.masked_fill(index < 0, n); };
  const torch::Tensor diff =
      padded.index_select(0, row(first)) - padded.index_select(0, row(second));
  return pair2_->forward(torch::relu(diff + pair1_->bias)).squeeze(-1);
}

}  // namespace rilo::discriminator
