#include "model/state_encoder.h"

#include <string>

#include "common/check.h"
#include "model/conv3x3.h"
#include "model/residual_norm_relu.h"

namespace rilo::model {
namespace nn = torch::nn;
namespace {

constexpr int64_t kPixelChunk = 1024;  // frames per convolution call (ForwardPixels)

}  // namespace

StateEncoderConfig EncoderConfigOf(const PolicyNetworkConfig& config) {
  StateEncoderConfig e;
  e.encoder = config.encoder;
  e.in_channels = config.in_channels;
  e.height = config.height;
  e.width = config.width;
  e.num_features = config.num_features;
  e.input = config.input;
  e.conv_layers = config.conv_layers;
  e.channels = config.channels;
  e.norm_groups = config.norm_groups;
  e.precision = config.precision;
  return e;
}

int PixelOutputSide(int side, int conv_layers) {
  for (int i = 0; i < conv_layers; ++i) side = (side - 1) / 2 + 1;  // 3x3, stride 2, padding 1
  return side;
}

StateEncoder::StateEncoder(nn::Module& owner, const StateEncoderConfig& config) : config_(config) {
  if (config_.encoder == Encoder::kPixels) {
    for (int i = 0; i < config_.conv_layers; ++i) {
      convs_.push_back(owner.register_module(
          "conv" + std::to_string(i),
          nn::Conv2d(nn::Conv2dOptions(i == 0 ? config_.in_channels : config_.channels,
                                       config_.channels, 3)
                         .stride(2)
                         .padding(1))));
    }
    return;
  }
  const int64_t in_channels = config_.input == InputEncoding::kPlanes ? 3 : 1;
  const int64_t c = config_.channels;
  for (int i = 0; i < config_.conv_layers; ++i) {
    convs_.push_back(owner.register_module(
        "conv" + std::to_string(i),
        nn::Conv2d(nn::Conv2dOptions(i == 0 ? in_channels : c, c, 3).padding(1))));
    if (i > 0 && config_.norm_groups > 0) {
      norms_.push_back(owner.register_module(
          "norm" + std::to_string(i), nn::GroupNorm(nn::GroupNormOptions(config_.norm_groups, c))));
    }
  }
}

int64_t StateEncoder::output_size() const {
  if (config_.encoder == Encoder::kPixels) {
    return int64_t{config_.channels} * PixelOutputSide(config_.height, config_.conv_layers) *
               PixelOutputSide(config_.width, config_.conv_layers) +
           config_.num_features;
  }
  return int64_t{config_.channels} * config_.height * config_.width + config_.num_features;
}

torch::Tensor StateEncoder::InputPlanes(const torch::Tensor& maps) const {
  if (config_.input == InputEncoding::kPaper) return (maps / 3.0).unsqueeze(1);
  return torch::stack({maps.eq(-1.0), maps.eq(2.0), maps.eq(3.0)}, 1).to(torch::kFloat32);
}

torch::Tensor StateEncoder::Forward(const torch::Tensor& maps, const torch::Tensor& features) {
  RILO_CHECK(!convs_.empty()) << "StateEncoder used before construction";
  if (config_.encoder == Encoder::kPixels) return ForwardPixels(maps, features);
  RILO_CHECK_EQ(maps.dim(), 3);
  RILO_CHECK_EQ(maps.size(1), config_.height);
  RILO_CHECK_EQ(maps.size(2), config_.width);
  RILO_CHECK_EQ(features.size(-1), config_.num_features);
  if (config_.precision == Precision::kBFloat16) return ForwardBf16(maps, features);
  auto conv = [&](size_t i, const torch::Tensor& in) {
    return Conv3x3(in, convs_[i]->weight, convs_[i]->bias);
  };
  torch::Tensor x = torch::relu(conv(0, InputPlanes(maps)));
  for (size_t i = 1; i < convs_.size(); ++i) {
    const torch::Tensor y = conv(i, x);
    if (norms_.empty()) {
      x = torch::relu(x + y);
    } else {
      const torch::nn::GroupNormOptions& norm = norms_[i - 1]->options;
      x = ResidualNormRelu(x, y, norms_[i - 1]->weight, norms_[i - 1]->bias, norm.num_groups(),
                           norm.eps(), false)[0];
    }
  }
  return torch::cat({x.flatten(1), features}, 1);
}

torch::Tensor StateEncoder::ForwardBf16(const torch::Tensor& maps, const torch::Tensor& features) {
  const auto bf16 = torch::kBFloat16;
  auto conv = [&](size_t i, const torch::Tensor& in) {
    return torch::conv2d(in, convs_[i]->weight.to(bf16), convs_[i]->bias.to(bf16), 1, 1);
  };
  // x is the float32 residual stream, x_bf16 the same values as the next convolution's input.
  torch::Tensor x_bf16 = torch::relu(conv(0, InputPlanes(maps).to(bf16)));
  torch::Tensor x = x_bf16.to(torch::kFloat32);
  for (size_t i = 1; i < convs_.size(); ++i) {
    const torch::Tensor y = conv(i, x_bf16);
    const bool last = i + 1 == convs_.size();
    if (norms_.empty()) {
      x = torch::relu(x + y.to(torch::kFloat32));
      if (!last) x_bf16 = x.to(bf16);
    } else {
      const torch::nn::GroupNormOptions& norm = norms_[i - 1]->options;
      const std::vector<torch::Tensor> out = ResidualNormRelu(
          x, y, norms_[i - 1]->weight, norms_[i - 1]->bias, norm.num_groups(), norm.eps(), !last);
      x = out[0];
      if (!last) x_bf16 = out[1];
    }
  }
  return torch::cat({x.flatten(1), features}, 1);
}

torch::Tensor StateEncoder::ForwardPixels(const torch::Tensor& maps,
                                          const torch::Tensor& features) {
  RILO_CHECK_EQ(maps.dim(), 4);
  RILO_CHECK_EQ(maps.size(1), config_.in_channels);
  RILO_CHECK_EQ(maps.size(2), config_.height);
  RILO_CHECK_EQ(maps.size(3), config_.width);
  RILO_CHECK_EQ(features.size(-1), config_.num_features);
  // In chunks of states: a learner's batch of long episodes is thousands of frames, and
  // oneDNN's convolutions over all of them at once ran at a fifth of the rate per state
  // (BM_DoomLearnerUpdate, length 525 against 100).
  std::vector<torch::Tensor> parts;
  for (const torch::Tensor& chunk : maps.split(kPixelChunk)) {
    torch::Tensor x = chunk;
    for (const nn::Conv2d& conv : convs_) {
      x = torch::elu(torch::conv2d(x, conv->weight, conv->bias, 2, 1));
    }
    parts.push_back(x.flatten(1));
  }
  return torch::cat({parts.size() == 1 ? parts[0] : torch::cat(parts), features}, 1);
}

int64_t EncoderMultiplyAdds(const StateEncoderConfig& c) {
  if (c.encoder == Encoder::kPixels) {
    int64_t macs = 0;
    int h = c.height;
    int w = c.width;
    for (int i = 0; i < c.conv_layers; ++i) {
      h = PixelOutputSide(h, 1);
      w = PixelOutputSide(w, 1);
      macs += int64_t{h} * w * c.channels * (i == 0 ? c.in_channels : c.channels) * 9;
    }
    return macs;
  }
  const int64_t cells = int64_t{c.height} * c.width;
  const int64_t in = c.input == InputEncoding::kPlanes ? 3 : 1;
  return cells * c.channels * in * 9 +
         int64_t{c.conv_layers - 1} * cells * c.channels * c.channels * 9;
}

}  // namespace rilo::model
