// Test-only: small policy-network configs, fast enough for unit tests.
#ifndef RILO_MODEL_TEST_NETWORKS_H_
#define RILO_MODEL_TEST_NETWORKS_H_

#include "model/network_config.h"

namespace rilo::model::testing {

// A side x side map, (x, y, tau) features, `actions` actions, `channels` channels in two
// norm groups, a head of 4 * channels.
inline PolicyNetworkConfig TinyNetwork(int side, int actions, int channels = 4,
                                       HeadKind head = HeadKind::kFeedForward) {
  PolicyNetworkConfig c;
  c.height = side;
  c.width = side;
  c.num_features = 3;
  c.num_actions = actions;
  c.channels = channels;
  c.norm_groups = 2;
  c.hidden = 4 * channels;
  c.head = head;
  return c;
}

}  // namespace rilo::model::testing

#endif  // RILO_MODEL_TEST_NETWORKS_H_
