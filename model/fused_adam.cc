#include "model/fused_adam.h"

#include <torch/torch.h>

#include <cmath>
#include <cstdint>

namespace rilo::model {
namespace {

struct Coefficients {
  float beta1, one_minus_beta1, beta2, one_minus_beta2;
  float sqrt_bias_correction2, eps, neg_step_size;
};

// The same arithmetic as LibTorch's composite update, in its order, per element:
// m = m b1 + (1 - b1) g; v = v b2 + (1 - b2) g g; p += -step (m / (sqrt(v) / sqrt(bc2) + eps)).
[[gnu::target_clones("avx512f", "avx2", "default")]] void Update(int64_t n, const Coefficients& c,
                                                                 const float* __restrict grad,
                                                                 float* __restrict param,
                                                                 float* __restrict exp_avg,
                                                                 float* __restrict exp_avg_sq) {
  for (int64_t i = 0; i < n; ++i) {
    const float g = grad[i];
    const float m = exp_avg[i] * c.beta1 + c.one_minus_beta1 * g;
    const float v = exp_avg_sq[i] * c.beta2 + c.one_minus_beta2 * g * g;
    exp_avg[i] = m;
    exp_avg_sq[i] = v;
    param[i] += c.neg_step_size * (m / (std::sqrt(v) / c.sqrt_bias_correction2 + c.eps));
  }
}

bool Fusable(const torch::Tensor& t) {
  return t.scalar_type() == torch::kFloat32 && t.is_contiguous() && t.device().is_cpu();
}

}  // namespace

torch::Tensor FusedAdam::step(LossClosure closure) {
  for (torch::optim::OptimizerParamGroup& group : param_groups()) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    if (options.weight_decay() != 0 || options.amsgrad()) return Adam::step(closure);
  }
  torch::NoGradGuard no_grad;
  torch::Tensor loss;
  if (closure) {
    at::AutoGradMode enable_grad(true);
    loss = closure();
  }
  for (torch::optim::OptimizerParamGroup& group : param_groups()) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    const double beta1 = std::get<0>(options.betas());
    const double beta2 = std::get<1>(options.betas());
    for (torch::Tensor& p : group.params()) {
      const torch::Tensor& grad = p.grad();
      if (!grad.defined()) continue;
      std::unique_ptr<torch::optim::OptimizerParamState>& slot =
          state()[c10::guts::to_string(p.unsafeGetTensorImpl())];
      if (!slot) {
        auto fresh = std::make_unique<torch::optim::AdamParamState>();
        fresh->step(0);
        fresh->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        fresh->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        slot = std::move(fresh);
      }
      auto& s = static_cast<torch::optim::AdamParamState&>(*slot);
      s.step(s.step() + 1);
      const double bias_correction1 = 1 - std::pow(beta1, static_cast<double>(s.step()));
      const double bias_correction2 = 1 - std::pow(beta2, static_cast<double>(s.step()));
      const double step_size = options.lr() / bias_correction1;
      torch::Tensor& exp_avg = s.exp_avg();
      torch::Tensor& exp_avg_sq = s.exp_avg_sq();
      if (Fusable(p) && Fusable(grad) && Fusable(exp_avg) && Fusable(exp_avg_sq) &&
          grad.numel() == p.numel()) {
        const Coefficients c{static_cast<float>(beta1),
                             static_cast<float>(1 - beta1),
                             static_cast<float>(beta2),
                             static_cast<float>(1 - beta2),
                             static_cast<float>(std::sqrt(bias_correction2)),
                             static_cast<float>(options.eps()),
                             static_cast<float>(-step_size)};
        Update(p.numel(), c, grad.data_ptr<float>(), p.data_ptr<float>(), exp_avg.data_ptr<float>(),
               exp_avg_sq.data_ptr<float>());
      } else {  // LibTorch's own update
        exp_avg.mul_(beta1).add_(grad, 1 - beta1);
        exp_avg_sq.mul_(beta2).addcmul_(grad, grad, 1 - beta2);
        const torch::Tensor denom =
            (exp_avg_sq.sqrt() / std::sqrt(bias_correction2)).add_(options.eps());
        p.addcdiv_(exp_avg, denom, -step_size);
      }
    }
  }
  return loss;
}

}  // namespace rilo::model
