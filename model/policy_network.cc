#include "model/policy_network.h"

#include "common/check.h"

namespace rilo::model {

namespace nn = torch::nn;

PolicyNetworkImpl::PolicyNetworkImpl(const PolicyNetworkConfig& config) : config_(config) {
  ValidatePolicyNetworkConfig(config_);
  const int64_t in_channels = config_.input == InputEncoding::kPlanes ? 3 : 1;
  const int64_t c = config_.channels;
  for (int i = 0; i < config_.conv_layers; ++i) {
    convs_.push_back(
        register_module("conv" + std::to_string(i),
                        nn::Conv2d(nn::Conv2dOptions(i == 0 ? in_channels : c, c, 3).padding(1))));
    if (i > 0 && config_.norm_groups > 0) {
      norms_.push_back(register_module(
          "norm" + std::to_string(i), nn::GroupNorm(nn::GroupNormOptions(config_.norm_groups, c))));
    }
  }
  if (config_.head == HeadKind::kFeedForward) {
    hidden_ = register_module("hidden", nn::Linear(encoding_size(), config_.hidden));
  } else {
    lstm_ = register_module("lstm", nn::LSTMCell(encoding_size(), config_.hidden));
  }
  policy_ = register_module("policy", nn::Linear(config_.hidden, config_.num_actions));
  value_ = register_module("value", nn::Linear(config_.hidden, 1));
  // Near-uniform initial policy: logits start at 1% of the default init. Adam's first steps
  // move every weight by about the learning rate in the sign of its gradient; through the
  // encoder's wide fan-in (16 x 13 x 13 inputs into the head) that coherent step moved the
  // logits so far that a 16-channel learner's entropy fell from 1.36 to 0.61 in one update
  // and to 3e-7 in 25 (docs/learning.md), and a collapsed policy gets no entropy gradient back.
  torch::NoGradGuard no_grad;
  policy_->weight.mul_(0.01);
  policy_->bias.zero_();
}

int64_t PolicyNetworkImpl::encoding_size() const {
  return int64_t{config_.channels} * config_.height * config_.width + config_.num_features;
}

torch::Tensor PolicyNetworkImpl::InputPlanes(const torch::Tensor& maps) const {
  if (config_.input == InputEncoding::kPaper) return (maps / 3.0).unsqueeze(1);
  return torch::stack({maps.eq(-1.0), maps.eq(2.0), maps.eq(3.0)}, 1).to(torch::kFloat32);
}

torch::Tensor PolicyNetworkImpl::Encode(const torch::Tensor& maps, const torch::Tensor& features) {
  RILO_CHECK_EQ(maps.dim(), 3);
  RILO_CHECK_EQ(maps.size(1), config_.height);
  RILO_CHECK_EQ(maps.size(2), config_.width);
  RILO_CHECK_EQ(features.size(-1), config_.num_features);
  torch::Tensor x = torch::relu(convs_[0]->forward(InputPlanes(maps)));
  for (size_t i = 1; i < convs_.size(); ++i) {
    torch::Tensor y = convs_[i]->forward(x);
    if (!norms_.empty()) y = norms_[i - 1]->forward(y);
    x = torch::relu(x + y);
  }
  return torch::cat({x.flatten(1), features}, 1);
}

RecurrentState PolicyNetworkImpl::InitialState(int64_t batch) const {
  if (config_.head != HeadKind::kLstm) return {};
  return {torch::zeros({batch, config_.hidden}), torch::zeros({batch, config_.hidden})};
}

PolicyOutput PolicyNetworkImpl::Step(const torch::Tensor& maps, const torch::Tensor& features,
                                     RecurrentState* state) {
  const torch::Tensor e = Encode(maps, features);
  torch::Tensor h;
  if (config_.head == HeadKind::kFeedForward) {
    h = torch::relu(hidden_->forward(e));
  } else {
    RILO_CHECK(state != nullptr && state->h.defined()) << "LSTM head needs a recurrent state";
    auto [next_h, next_c] = lstm_->forward(e, std::make_tuple(state->h, state->c));
    state->h = next_h;
    state->c = next_c;
    h = next_h;
  }
  return {policy_->forward(h), value_->forward(h).squeeze(-1)};
}

PolicyOutput PolicyNetworkImpl::Sequence(const torch::Tensor& maps, const torch::Tensor& features) {
  RILO_CHECK_EQ(maps.dim(), 4);
  const int64_t t_len = maps.size(0);
  const int64_t batch = maps.size(1);
  const torch::Tensor e =
      Encode(maps.flatten(0, 1), features.flatten(0, 1)).view({t_len, batch, -1});
  torch::Tensor h;
  if (config_.head == HeadKind::kFeedForward) {
    h = torch::relu(hidden_->forward(e));
  } else {
    RecurrentState state = InitialState(batch);
    std::vector<torch::Tensor> outputs;
    outputs.reserve(static_cast<size_t>(t_len));
    for (int64_t t = 0; t < t_len; ++t) {
      auto [next_h, next_c] = lstm_->forward(e[t], std::make_tuple(state.h, state.c));
      state = {next_h, next_c};
      outputs.push_back(next_h);
    }
    h = torch::stack(outputs, 0);
  }
  return {policy_->forward(h), value_->forward(h).squeeze(-1)};
}

int64_t MultiplyAddsPerState(const PolicyNetworkConfig& c) {
  const int64_t cells = int64_t{c.height} * c.width;
  const int64_t in = c.input == InputEncoding::kPlanes ? 3 : 1;
  int64_t macs = cells * c.channels * in * 9;
  macs += int64_t{c.conv_layers - 1} * cells * c.channels * c.channels * 9;
  const int64_t enc = cells * c.channels + c.num_features;
  macs += c.head == HeadKind::kFeedForward ? enc * c.hidden : 4 * c.hidden * (enc + c.hidden);
  macs += int64_t{c.hidden} * (c.num_actions + 1);
  return macs;
}

}  // namespace rilo::model
