// The reward the learner optimizes (paper section 3.2): r_t = r_env + lambda * tau * r_imt,
// with weights so that pure imitation (no env reward) and the sparse-RL baseline (no
// discriminator: no r_imt) are the same formula. Thread safety: pure functions.
#ifndef RILO_LEARNER_REWARD_ASSEMBLY_H_
#define RILO_LEARNER_REWARD_ASSEMBLY_H_

#include "rilo/trajectory.pb.h"

namespace rilo::learner {

struct RewardWeights {
  double env = 1.0;        // 0: pure imitation
  double imitation = 1.0;  // the paper's lambda
};

// For action `step` of `t`: weights.env * rewards[step] + weights.imitation * tau *
// imitation_rewards[step]. A trajectory without imitation rewards (tau = 0, or no
// discriminator in the run) contributes none.
double AssembledReward(const RewardWeights& weights, const Trajectory& t, int step);

}  // namespace rilo::learner

#endif  // RILO_LEARNER_REWARD_ASSEMBLY_H_
