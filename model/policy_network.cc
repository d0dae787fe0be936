#include "model/policy_network.h"

#include "common/check.h"

namespace rilo::model {

namespace nn = torch::nn;

PolicyNetworkImpl::PolicyNetworkImpl(const PolicyNetworkConfig& config) : config_(config) {
  ValidatePolicyNetworkConfig(config_);
  encoder_ = StateEncoder(*this, EncoderConfigOf(config_));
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

int64_t PolicyNetworkImpl::encoding_size() const { return encoder_.output_size(); }

torch::Tensor PolicyNetworkImpl::Encode(const torch::Tensor& maps, const torch::Tensor& features) {
  return encoder_.Forward(maps, features);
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

PolicyOutput PolicyNetworkImpl::Sequence(const torch::Tensor& maps, const torch::Tensor& features,
                                         RecurrentState* start) {
  RILO_CHECK_EQ(maps.dim(), config_.encoder == Encoder::kPixels ? 5 : 4);
  const int64_t t_len = maps.size(0);
  const int64_t batch = maps.size(1);
  const torch::Tensor e =
      Encode(maps.flatten(0, 1), features.flatten(0, 1)).view({t_len, batch, -1});
  torch::Tensor h;
  if (config_.head == HeadKind::kFeedForward) {
    h = torch::relu(hidden_->forward(e));
  } else {
    RecurrentState state = start != nullptr ? *start : InitialState(batch);
    RILO_CHECK(state.h.defined() && state.h.size(0) == batch);
    std::vector<torch::Tensor> outputs;
    outputs.reserve(static_cast<size_t>(t_len));
    // unbind, not e[t]: the backward of each e[t] is a zero tensor the size of all of e with
    // one step filled, so T steps cost O(T^2) (at doom-myway's 525 steps, most of an update);
    // unbind's backward stacks the T gradients once.
    const std::vector<torch::Tensor> steps = e.unbind(0);
    for (int64_t t = 0; t < t_len; ++t) {
      auto [next_h, next_c] =
          lstm_->forward(steps[static_cast<size_t>(t)], std::make_tuple(state.h, state.c));
      state = {next_h, next_c};
      outputs.push_back(next_h);
    }
    h = torch::stack(outputs, 0);
    if (start != nullptr) *start = state;
  }
  return {policy_->forward(h), value_->forward(h).squeeze(-1)};
}

int64_t MultiplyAddsPerState(const PolicyNetworkConfig& c) {
  int64_t macs = EncoderMultiplyAdds(EncoderConfigOf(c));
  const int64_t enc = int64_t{c.height} * c.width * c.channels + c.num_features;
  macs += c.head == HeadKind::kFeedForward ? enc * c.hidden : 4 * c.hidden * (enc + c.hidden);
  macs += int64_t{c.hidden} * (c.num_actions + 1);
  return macs;
}

}  // namespace rilo::model
