#include "learner/a2c_loss.h"

#include <cmath>

#include "common/check.h"

namespace rilo::learner {

torch::Tensor BehaviourLogProbs(const torch::Tensor& logits, const torch::Tensor& actions,
                                double epsilon) {
  const torch::Tensor log_pi = torch::log_softmax(logits, -1);
  const torch::Tensor taken = log_pi.gather(-1, actions.unsqueeze(-1)).squeeze(-1);
  if (epsilon <= 0.0) return taken;
  const auto k = static_cast<double>(logits.size(-1));
  // log((1 - eps) pi + eps / K) = logaddexp(log(1 - eps) + log pi, log(eps / K)).
  return torch::logaddexp(taken + std::log1p(-epsilon),
                          torch::full_like(taken, std::log(epsilon / k)));
}

A2CLossTerms A2CLoss(const torch::Tensor& logits, const torch::Tensor& values,
                     const torch::Tensor& actions, const torch::Tensor& advantages,
                     const torch::Tensor& value_targets, const torch::Tensor& mask,
                     const A2CLossOptions& options) {
  RILO_CHECK_EQ(logits.dim(), 3);
  RILO_CHECK(values.sizes() == mask.sizes());
  RILO_CHECK(actions.sizes() == mask.sizes());
  const torch::Tensor count = options.state_count > 0
                                  ? torch::full({}, options.state_count, mask.options())
                                  : mask.sum().clamp_min(1.0);
  const torch::Tensor log_pi = torch::log_softmax(logits, -1);
  const torch::Tensor taken = BehaviourLogProbs(logits, actions, options.behaviour_epsilon);

  A2CLossTerms terms;
  terms.policy = -(taken * advantages.detach() * mask).sum() / count;
  const torch::Tensor error = values - value_targets.detach();
  const torch::Tensor per_step =
      options.huber_delta > 0
          ? torch::nn::functional::huber_loss(values, value_targets.detach(),
                                              torch::nn::functional::HuberLossFuncOptions()
                                                  .reduction(torch::kNone)
                                                  .delta(options.huber_delta))
          : 0.5 * error * error;
  terms.value = (per_step * mask).sum() / count;
  const torch::Tensor entropy = -(torch::exp(log_pi) * log_pi).sum(-1);
  terms.entropy = (entropy * mask).sum() / count;
  terms.total =
      terms.policy + options.value_coef * terms.value - options.entropy_coef * terms.entropy;
  return terms;
}

}  // namespace rilo::learner
