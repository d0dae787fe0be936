// Value targets and advantages for batches of episodes, as [T, B] tensors padded past each
// episode's end (mask 1 on real steps, 0 on padding). Every episode ends in a terminal state
// (goal, trap or timeout), so nothing is bootstrapped past its last step; V-trace also takes
// windows of longer episodes (the learner's unroll), bootstrapped where an episode goes on.
// Pure functions without gradients; tested against hand-computed cases.
// Thread safety: pure.
#ifndef RILO_LEARNER_RETURNS_H_
#define RILO_LEARNER_RETURNS_H_

#include <torch/torch.h>

namespace rilo::learner {

// G_t = r_t + gamma * G_{t+1}, with G = 0 after the last real step.
torch::Tensor DiscountedReturns(const torch::Tensor& rewards, const torch::Tensor& mask,
                                double gamma);

// Generalized advantage estimation: delta_t = r_t + gamma V_{t+1} - V_t (V = 0 past the
// end), A_t = delta_t + gamma lambda A_{t+1}. lambda 1 gives G_t - V_t, lambda 0 gives delta_t.
torch::Tensor GeneralizedAdvantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                    const torch::Tensor& mask, double gamma, double lambda);

struct VTraceTargets {
  torch::Tensor vs;             // value targets
  torch::Tensor pg_advantages;  // advantages for the policy gradient
};

// V-trace (Espeholt et al. 2018, IMPALA) for episodes acted by an older policy mu and
// learned by pi: log_rhos = log pi(a_t|s_t) - log mu(a_t|s_t);
//   rho_t = min(rho_bar, e^log_rho), c_t = lambda min(c_bar, e^log_rho),
//   vs_t = V_t + rho_t (r_t + gamma V_{t+1} - V_t) + gamma c_t (vs_{t+1} - V_{t+1}),
//   pg_advantage_t = rho_t (r_t + gamma vs_{t+1} - V_t),
// with V and vs = 0 past the end. On-policy (log_rhos = 0, bars >= 1, lambda = 1) vs is the
// discounted return. `bootstrap` ([B], optional) is V of the state after the window's last
// row for episodes that go on past the window (IMPALA's truncated unroll: V and vs there are
// the bootstrap value), 0 for those that end within it.
VTraceTargets VTrace(const torch::Tensor& log_rhos, const torch::Tensor& rewards,
                     const torch::Tensor& values, const torch::Tensor& mask, double gamma,
                     double rho_bar = 1.0, double c_bar = 1.0, double lambda = 1.0,
                     const torch::Tensor& bootstrap = {});

}  // namespace rilo::learner

#endif  // RILO_LEARNER_RETURNS_H_
