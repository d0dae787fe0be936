#include "learner/reward_assembly.h"

#include "common/check.h"

namespace rilo::learner {

double AssembledReward(const RewardWeights& weights, const Trajectory& t, int step) {
  RILO_CHECK(step >= 0 && step < t.rewards_size()) << "step " << step;
  const bool imitated = t.tau() && t.imitation_rewards_size() == t.rewards_size();
  const double imitation = imitated ? t.imitation_rewards(step) : 0.0;
  return weights.env * t.rewards(step) + weights.imitation * imitation;
}

}  // namespace rilo::learner
