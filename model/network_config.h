// Sizes and choices of the policy network, separate from the LibTorch code so that configs,
// flags and validation need no torch headers. Thread safety: value types.
#ifndef RILO_MODEL_NETWORK_CONFIG_H_
#define RILO_MODEL_NETWORK_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

namespace rilo::model {

// How the map plane reaches the first convolution.
enum class InputEncoding {
  kPaper,   // the paper's single plane (3 goal, 2 agent, -1 trap, 0 empty), divided by 3
  kPlanes,  // three 0/1 planes: trap, agent, goal (learned better in our prototype)
};

// What the encoder's convolutions compute in. The weights, the residual stream, the
// normalization statistics and the head stay float32 in both.
enum class Precision {
  kFloat32,
  // bfloat16 convolutions (oneDNN; on CPUs with AMX or AVX-512 BF16 these run on bf16
  // instructions), their outputs normalized in float32 (model/residual_norm_relu.h).
  kBFloat16,
};

// The state encoder's design.
enum class Encoder {
  // Grids (the paper's appendix B): conv_layers 3x3 convolutions at stride 1, every layer
  // after the first residual with GroupNorm, on one map plane in `input`'s encoding.
  kResidual,
  // doom-myway (Pathak et al. 2017's A3C encoder): conv_layers 3x3 convolutions at stride 2,
  // padding 1, each followed by ELU, on in_channels planes of pixels in [0, 1]; no
  // normalization (norm_groups is ignored).
  kPixels,
};

enum class HeadKind {
  kFeedForward,  // FC + ReLU (the paper's grid-f head)
  kLstm,         // LSTM cell (the paper's grid-p head: the view needs memory)
};

struct PolicyNetworkConfig {
  // Observation shape: one map plane of height x width, num_features extra floats ((x, y),
  // plus the tau bit when self-exploration is on).
  int height = 13;
  int width = 13;
  int num_features = 3;
  int num_actions = 4;
  Encoder encoder = Encoder::kResidual;
  // kPixels: the map's planes (3 per RGB frame times the frame stack); kResidual reads one.
  int in_channels = 1;
  InputEncoding input = InputEncoding::kPlanes;
  // The encoder: conv_layers 3x3 convolutions of `channels` channels; every layer after the
  // first is residual, x = relu(x + norm(conv(x))), with GroupNorm of norm_groups groups
  // (0: no normalization).
  int conv_layers = 5;
  int channels = 16;
  int norm_groups = 4;
  Precision precision = Precision::kFloat32;
  HeadKind head = HeadKind::kFeedForward;
  int hidden = 256;
};

// The shape of a batch of maps the network reads: [batch, H, W] for kResidual (one plane of
// cell codes), [batch, in_channels, H, W] for kPixels.
std::vector<int64_t> MapShape(const PolicyNetworkConfig& config, int64_t batch);

// Throws InputError naming the field.
void ValidatePolicyNetworkConfig(const PolicyNetworkConfig& config);

}  // namespace rilo::model

#endif  // RILO_MODEL_NETWORK_CONFIG_H_
