#include "model/network_config.h"

#include "common/error.h"

namespace rilo::model {
namespace {

void Require(bool ok, const std::string& field, int value, const std::string& accepted) {
  if (!ok) {
    throw InputError("network config: " + field + " = " + std::to_string(value) +
                     " is invalid; accepted: " + accepted);
  }
}

}  // namespace

std::vector<int64_t> MapShape(const PolicyNetworkConfig& config, int64_t batch) {
  if (config.encoder == Encoder::kPixels) {
    return {batch, config.in_channels, config.height, config.width};
  }
  return {batch, config.height, config.width};
}

void ValidatePolicyNetworkConfig(const PolicyNetworkConfig& c) {
  // Grids are at most 16 cells a side; frames of pixels may be larger.
  const bool pixels = c.encoder == Encoder::kPixels;
  const int side = pixels ? 256 : 64;
  const std::string sides = pixels ? "1 to 256" : "1 to 64";
  Require(c.height >= 1 && c.height <= side, "height", c.height, sides);
  Require(c.width >= 1 && c.width <= side, "width", c.width, sides);
  Require(c.in_channels >= 1 && c.in_channels <= 64, "in_channels", c.in_channels, "1 to 64");
  Require(c.num_features >= 0 && c.num_features <= 64, "num_features", c.num_features, "0 to 64");
  Require(c.num_actions >= 1 && c.num_actions <= 64, "num_actions", c.num_actions, "1 to 64");
  Require(c.conv_layers >= 1 && c.conv_layers <= 32, "conv_layers", c.conv_layers, "1 to 32");
  Require(c.channels >= 1 && c.channels <= 1024, "channels", c.channels, "1 to 1024");
  Require(c.norm_groups >= 0 && (c.norm_groups == 0 || c.channels % c.norm_groups == 0),
          "norm_groups", c.norm_groups, "0, or a divisor of channels");
  if (pixels && c.precision == Precision::kBFloat16) {
    throw InputError(
        "network config: precision bf16 is for the grids' residual encoder; "
        "accepted with pixels: fp32");
  }
  Require(c.hidden >= 1 && c.hidden <= 8192, "hidden", c.hidden, "1 to 8192");
}

}  // namespace rilo::model
