// The advantage actor-critic loss on a padded [T, B] batch: policy gradient with given
// advantages, a value loss toward given targets, and an entropy bonus. Pure; tested for the
// sign of its gradient on toy cases. Thread safety: pure.
#ifndef RILO_LEARNER_A2C_LOSS_H_
#define RILO_LEARNER_A2C_LOSS_H_

#include <torch/torch.h>

namespace rilo::learner {

struct A2CLossOptions {
  double value_coef = 0.25;
  double entropy_coef = 0.01;
  // Huber loss beyond this error (0: plain squared error / 2).
  double huber_delta = 1.0;
  // The actors' epsilon-greedy rate. The policy gradient uses the log-probability of the
  // behaviour that sampled the action, log((1 - eps) pi(a) + eps / K), so that epsilon's
  // random actions do not sharpen pi (measured in shared/notes/rl-findings.md).
  double behaviour_epsilon = 0.0;
  // The sums over states are divided by this many states; 0: by the mask's count. A shard of
  // a batch passes the whole batch's count, so that the shards' losses (and gradients) add up
  // to the batch's.
  double state_count = 0.0;
};

struct A2CLossTerms {
  torch::Tensor total;    // scalar to minimize
  torch::Tensor policy;   // -mean(log_prob * advantage)
  torch::Tensor value;    // mean value error (Huber or squared / 2)
  torch::Tensor entropy;  // mean policy entropy (nats)
};

// logits [T, B, K], values [T, B], actions [T, B] (int64), advantages and value_targets
// [T, B] (no gradient flows into them), mask [T, B]. Means are over real steps.
A2CLossTerms A2CLoss(const torch::Tensor& logits, const torch::Tensor& values,
                     const torch::Tensor& actions, const torch::Tensor& advantages,
                     const torch::Tensor& value_targets, const torch::Tensor& mask,
                     const A2CLossOptions& options);

// log pi(a) of the sampled actions under the behaviour mixture above: [T, B].
torch::Tensor BehaviourLogProbs(const torch::Tensor& logits, const torch::Tensor& actions,
                                double epsilon);

}  // namespace rilo::learner

#endif  // RILO_LEARNER_A2C_LOSS_H_
