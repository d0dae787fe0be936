#include "learner/returns.h"

#include "common/check.h"

namespace rilo::learner {
namespace {

void CheckShapes(const torch::Tensor& a, const torch::Tensor& mask) {
  RILO_CHECK_EQ(a.dim(), 2) << "expected [T, B]";
  RILO_CHECK(a.sizes() == mask.sizes()) << "shape mismatch";
}

}  // namespace

torch::Tensor DiscountedReturns(const torch::Tensor& rewards, const torch::Tensor& mask,
                                double gamma) {
  CheckShapes(rewards, mask);
  torch::NoGradGuard no_grad;
  const torch::Tensor r = rewards * mask;
  torch::Tensor out = torch::zeros_like(r);
  torch::Tensor next = torch::zeros({r.size(1)}, r.options());
  for (int64_t t = r.size(0) - 1; t >= 0; --t) {
    next = (r[t] + gamma * next) * mask[t];
    out[t] = next;
  }
  return out;
}

torch::Tensor GeneralizedAdvantages(const torch::Tensor& rewards, const torch::Tensor& values,
                                    const torch::Tensor& mask, double gamma, double lambda) {
  CheckShapes(rewards, mask);
  CheckShapes(values, mask);
  torch::NoGradGuard no_grad;
  const torch::Tensor r = rewards * mask;
  const torch::Tensor v = values.detach() * mask;
  torch::Tensor out = torch::zeros_like(r);
  torch::Tensor next_advantage = torch::zeros({r.size(1)}, r.options());
  torch::Tensor next_value = torch::zeros({r.size(1)}, r.options());
  for (int64_t t = r.size(0) - 1; t >= 0; --t) {
    const torch::Tensor delta = r[t] + gamma * next_value - v[t];
    next_advantage = (delta + gamma * lambda * next_advantage) * mask[t];
    out[t] = next_advantage;
    next_value = v[t];
  }
  return out;
}

VTraceTargets VTrace(const torch::Tensor& log_rhos, const torch::Tensor& rewards,
                     const torch::Tensor& values, const torch::Tensor& mask, double gamma,
                     double rho_bar, double c_bar, double lambda, const torch::Tensor& bootstrap) {
  CheckShapes(log_rhos, mask);
  RILO_CHECK(!bootstrap.defined() || bootstrap.sizes() == mask[0].sizes());
  CheckShapes(rewards, mask);
  CheckShapes(values, mask);
  torch::NoGradGuard no_grad;
  const torch::Tensor ratio = torch::exp(log_rhos.detach()) * mask;
  const torch::Tensor rho = torch::clamp_max(ratio, rho_bar);
  const torch::Tensor c = lambda * torch::clamp_max(ratio, c_bar);
  const torch::Tensor r = rewards * mask;
  const torch::Tensor v = values.detach() * mask;
  const int64_t t_len = r.size(0);
  // V_{t+1} and, after the loop, vs_{t+1}: zero past the end of each episode.
  torch::Tensor next_values = torch::zeros_like(v);
  if (t_len > 1) next_values.slice(0, 0, t_len - 1).copy_(v.slice(0, 1));
  if (bootstrap.defined()) next_values[t_len - 1].copy_(bootstrap.detach());
  torch::Tensor vs = torch::zeros_like(v);
  torch::Tensor next_vs_minus_v = torch::zeros({r.size(1)}, r.options());
  for (int64_t t = t_len - 1; t >= 0; --t) {
    const torch::Tensor delta = rho[t] * (r[t] + gamma * next_values[t] - v[t]);
    next_vs_minus_v = (delta + gamma * c[t] * next_vs_minus_v) * mask[t];
    vs[t] = v[t] + next_vs_minus_v;
  }
  torch::Tensor next_vs = torch::zeros_like(vs);
  if (t_len > 1) next_vs.slice(0, 0, t_len - 1).copy_(vs.slice(0, 1));
  if (bootstrap.defined()) next_vs[t_len - 1].copy_(bootstrap.detach());
  next_vs = next_vs * mask;  // padding beyond an episode holds vs = 0 already
  const torch::Tensor pg = rho * (r + gamma * next_vs - v) * mask;
  return {vs * mask, pg};
}

}  // namespace rilo::learner
