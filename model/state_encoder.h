// The state encoders, shared by the policy network and the discriminator (each with its own
// weights). kResidual, the paper's for grids (appendix B): the map as input planes,
// `conv_layers` 3x3 convolutions, every layer after the first residual,
// x = relu(x + norm(conv(x))), flattened and joined with the extra features. kPixels, for
// doom-myway's frames: `conv_layers` 3x3 convolutions at stride 2 with ELU (Pathak et al.),
// flattened and joined with the features. With Precision::kBFloat16 the convolutions run in
// bfloat16 on cast weights while the residual stream stays float32 (ResidualNormRelu hands each
// convolution its bf16 input). Not a module of its own: it registers its layers in the owning
// module as conv0, conv1, ... and norm1, norm2, ..., so a network's parameter names stay flat.
// Thread safety: as the owning module (one thread at a time).
#ifndef RILO_MODEL_STATE_ENCODER_H_
#define RILO_MODEL_STATE_ENCODER_H_

#include <torch/torch.h>

#include <vector>

#include "model/network_config.h"

namespace rilo::model {

struct StateEncoderConfig {
  Encoder encoder = Encoder::kResidual;
  int in_channels = 1;  // kPixels: the input planes
  int height = 13;
  int width = 13;
  int num_features = 3;
  InputEncoding input = InputEncoding::kPlanes;
  int conv_layers = 5;
  int channels = 16;
  int norm_groups = 4;  // 0: no normalization
  Precision precision = Precision::kFloat32;
};

// The encoder part of a policy network's config.
StateEncoderConfig EncoderConfigOf(const PolicyNetworkConfig& config);

class StateEncoder {
 public:
  StateEncoder() = default;
  StateEncoder(torch::nn::Module& owner, const StateEncoderConfig& config);

  // maps [N, H, W] in the paper's cell codes (kResidual) or [N, in_channels, H, W] pixels
  // (kPixels), features [N, F] -> [N, output_size()].
  torch::Tensor Forward(const torch::Tensor& maps, const torch::Tensor& features);
  int64_t output_size() const;
  const StateEncoderConfig& config() const { return config_; }

 private:
  torch::Tensor InputPlanes(const torch::Tensor& maps) const;
  torch::Tensor ForwardBf16(const torch::Tensor& maps, const torch::Tensor& features);
  torch::Tensor ForwardPixels(const torch::Tensor& maps, const torch::Tensor& features);

  StateEncoderConfig config_;
  std::vector<torch::nn::Conv2d> convs_;
  std::vector<torch::nn::GroupNorm> norms_;
};

// The side of kPixels' output after conv_layers stride-2 convolutions of a side of `side`.
int PixelOutputSide(int side, int conv_layers);

// Multiply-adds of one state through the encoder.
int64_t EncoderMultiplyAdds(const StateEncoderConfig& config);

}  // namespace rilo::model

#endif  // RILO_MODEL_STATE_ENCODER_H_
