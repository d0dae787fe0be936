#include "learner/reward_assembly.h"

#include <gtest/gtest.h>

namespace rilo::learner {
namespace {

Trajectory Scored(bool tau) {
  Trajectory t;
  t.set_tau(tau);
  for (float r : {-0.01f, 0.09f, 1.0f}) t.add_rewards(r);
  if (tau) {
    for (float r : {0.5f, -0.25f, 0.125f}) t.add_imitation_rewards(r);
  }
  return t;
}

TEST(AssembledRewardTest, EnvPlusLambdaTimesImitation) {
  const Trajectory t = Scored(true);
  RewardWeights w;
  EXPECT_NEAR(AssembledReward(w, t, 0), -0.01 + 0.5, 1e-7);
  EXPECT_NEAR(AssembledReward(w, t, 1), 0.09 - 0.25, 1e-7);
  w.imitation = 2.0;
  EXPECT_NEAR(AssembledReward(w, t, 2), 1.0 + 2 * 0.125, 1e-7);
}

TEST(AssembledRewardTest, PureImitationDropsTheEnvReward) {
  RewardWeights w;
  w.env = 0.0;
  EXPECT_NEAR(AssembledReward(w, Scored(true), 2), 0.125, 1e-7);
}

TEST(AssembledRewardTest, TauZeroOrUnscoredLearnsTheEnvRewardOnly) {
  RewardWeights w;
  EXPECT_NEAR(AssembledReward(w, Scored(false), 1), 0.09, 1e-7);
  // Imitation rewards on a tau = 0 episode (a discriminator should not send them) are ignored.
  Trajectory odd = Scored(true);
  odd.set_tau(false);
  EXPECT_NEAR(AssembledReward(w, odd, 0), -0.01, 1e-7);
}

}  // namespace
}  // namespace rilo::learner
