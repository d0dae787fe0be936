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

void ValidatePolicyNetworkConfig(const PolicyNetworkConfig& c) {
  Require(c.height >= 1 && c.height <= 64, "height", c.height, "1 to 64");
  Require(c.width >= 1 && c.width <= 64, "width", c.width, "1 to 64");
  Require(c.num_features >= 0 && c.num_features <= 64, "num_features", c.num_features, "0 to 64");
  Require(c.num_actions >= 1 && c.num_actions <= 64, "num_actions", c.num_actions, "1 to 64");
  Require(c.conv_layers >= 1 && c.conv_layers <= 32, "conv_layers", c.conv_layers, "1 to 32");
  Require(c.channels >= 1 && c.channels <= 1024, "channels", c.channels, "1 to 1024");
  Require(c.norm_groups >= 0 && (c.norm_groups == 0 || c.channels % c.norm_groups == 0),
          "norm_groups", c.norm_groups, "0, or a divisor of channels");
  Require(c.hidden >= 1 && c.hidden <= 8192, "hidden", c.hidden, "1 to 8192");
}

}  // namespace rilo::model
