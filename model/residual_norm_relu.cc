#include "model/residual_norm_relu.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/check.h"

namespace rilo::model {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// Conversions the compiler vectorizes (LibTorch's BFloat16 constructor branches per value).
inline float ToFloat(float v) { return v; }
inline float ToFloat(uint16_t bf16) {
  const uint32_t bits = static_cast<uint32_t>(bf16) << 16;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
// Round to nearest even; NaN stays NaN.
inline uint16_t Bf16Bits(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  const uint32_t rounded = (bits + 0x7FFFu + ((bits >> 16) & 1u)) >> 16;
  return f != f ? uint16_t{0x7FC0} : static_cast<uint16_t>(rounded);
}
template <typename T>
inline T FromFloat(float v);
template <>
inline float FromFloat<float>(float v) {
  return v;
}
template <>
inline uint16_t FromFloat<uint16_t>(float v) {
  return Bf16Bits(v);
}

struct Shape {
  int64_t n, c, hw, groups;
  int64_t per_group() const { return c / groups * hw; }
};

Shape ShapeOf(const torch::Tensor& y, int64_t groups) {
  return {y.size(0), y.size(1), y.size(2) * y.size(3), groups};
}

// Sums in kLanes independent accumulators, so that the loop vectorizes without reordering
// float additions across iterations (no -ffast-math needed).
constexpr int64_t kLanes = 16;

template <typename Y, typename F>
[[gnu::always_inline]] inline float LaneSum(int64_t count, const Y* __restrict v, F f) {
  float lanes[kLanes] = {};
  int64_t i = 0;
  for (; i + kLanes <= count; i += kLanes) {
    for (int64_t j = 0; j < kLanes; ++j) lanes[j] += f(ToFloat(v[i + j]));
  }
  float sum = 0;
  for (; i < count; ++i) sum += f(ToFloat(v[i]));
  for (int64_t j = 0; j < kLanes; ++j) sum += lanes[j];
  return sum;
}

// Forward: mean and rstd per (n, group), out = max(0, x + (y - mean) * rstd * gamma + beta).
template <typename Y>
[[gnu::always_inline]] inline void ForwardKernel(
    const Shape& s, float eps, const float* __restrict x, const Y* __restrict y,
    const float* __restrict gamma, const float* __restrict beta, float* __restrict out,
    uint16_t* __restrict out_bf16, float* __restrict mean_out, float* __restrict rstd_out) {
  const int64_t cpg = s.c / s.groups;
  const int64_t m = s.per_group();
  for (int64_t n = 0; n < s.n; ++n) {
    for (int64_t g = 0; g < s.groups; ++g) {
      const int64_t base = (n * s.c + g * cpg) * s.hw;
      const float mean = LaneSum(m, y + base, [](float v) { return v; }) / static_cast<float>(m);
      const float squares =
          LaneSum(m, y + base, [mean](float v) { return (v - mean) * (v - mean); });
      const float rstd = 1.0f / std::sqrt(squares / static_cast<float>(m) + eps);
      mean_out[n * s.groups + g] = mean;
      rstd_out[n * s.groups + g] = rstd;
      for (int64_t k = 0; k < cpg; ++k) {
        const int64_t c = g * cpg + k;
        const float scale = rstd * gamma[c];
        const float shift = beta[c] - mean * scale;
        const int64_t at = base + k * s.hw;
        for (int64_t i = 0; i < s.hw; ++i) {
          out[at + i] = std::max(0.0f, x[at + i] + ToFloat(y[at + i]) * scale + shift);
        }
        if (out_bf16 != nullptr) {
          for (int64_t i = 0; i < s.hw; ++i) out_bf16[at + i] = Bf16Bits(out[at + i]);
        }
      }
    }
  }
}

// Backward. g = (grad_out + grad_out_bf16) where out > 0; grad_x = g; with
// xhat = (y - mean) * rstd and dxhat = g * gamma, per group
// grad_y = rstd * (dxhat - mean(dxhat) - xhat * mean(dxhat * xhat)); grad_gamma = sum g xhat,
// grad_beta = sum g over (n, h, w).
template <typename Y>
[[gnu::always_inline]] inline void BackwardKernel(
    const Shape& s, const float* __restrict grad_out, const uint16_t* __restrict grad_out_bf16,
    const Y* __restrict y, const float* __restrict out, const float* __restrict gamma,
    const float* __restrict mean_in, const float* __restrict rstd_in, float* __restrict grad_x,
    Y* __restrict grad_y, float* __restrict grad_gamma, float* __restrict grad_beta) {
  const int64_t cpg = s.c / s.groups;
  const auto m = static_cast<float>(s.per_group());
  for (int64_t n = 0; n < s.n; ++n) {
    for (int64_t g = 0; g < s.groups; ++g) {
      const int64_t base = (n * s.c + g * cpg) * s.hw;
      const float mean = mean_in[n * s.groups + g];
      const float rstd = rstd_in[n * s.groups + g];
      float m1 = 0;  // sum over the group of dxhat
      float m2 = 0;  // sum of dxhat * xhat
      for (int64_t k = 0; k < cpg; ++k) {
        const int64_t c = g * cpg + k;
        const int64_t at = base + k * s.hw;
        float* __restrict gx = grad_x + at;
        const float* __restrict o = out + at;
        if (grad_out != nullptr && grad_out_bf16 != nullptr) {
          for (int64_t i = 0; i < s.hw; ++i) {
            const float gi = grad_out[at + i] + ToFloat(grad_out_bf16[at + i]);
            gx[i] = o[i] > 0.0f ? gi : 0.0f;
          }
        } else if (grad_out != nullptr) {
          for (int64_t i = 0; i < s.hw; ++i) {
            const float gi = grad_out[at + i];
            gx[i] = o[i] > 0.0f ? gi : 0.0f;
          }
        } else {
          for (int64_t i = 0; i < s.hw; ++i) {
            const float gi = ToFloat(grad_out_bf16[at + i]);
            gx[i] = o[i] > 0.0f ? gi : 0.0f;
          }
        }
        // sum g and sum g (y - mean), each in kLanes accumulators.
        float lanes_g[kLanes] = {};
        float lanes_gy[kLanes] = {};
        int64_t i = 0;
        for (; i + kLanes <= s.hw; i += kLanes) {
          for (int64_t j = 0; j < kLanes; ++j) {
            lanes_g[j] += gx[i + j];
            lanes_gy[j] += gx[i + j] * (ToFloat(y[at + i + j]) - mean);
          }
        }
        float sum_g = 0;
        float sum_gy = 0;
        for (; i < s.hw; ++i) {
          sum_g += gx[i];
          sum_gy += gx[i] * (ToFloat(y[at + i]) - mean);
        }
        for (int64_t j = 0; j < kLanes; ++j) {
          sum_g += lanes_g[j];
          sum_gy += lanes_gy[j];
        }
        const float sum_gx = sum_gy * rstd;
        grad_beta[c] += sum_g;
        grad_gamma[c] += sum_gx;
        m1 += gamma[c] * sum_g;
        m2 += gamma[c] * sum_gx;
      }
      m1 /= m;
      m2 /= m;
      for (int64_t k = 0; k < cpg; ++k) {
        const int64_t c = g * cpg + k;
        const int64_t at = base + k * s.hw;
        const float a = rstd * gamma[c];
        // grad_y = a * g - rstd * (m1 - mean * rstd * m2) - y * rstd^2 * m2.
        const float b = -rstd * (m1 - mean * rstd * m2);
        const float c2 = -rstd * rstd * m2;
        for (int64_t i2 = 0; i2 < s.hw; ++i2) {
          grad_y[at + i2] = FromFloat<Y>(a * grad_x[at + i2] + b + c2 * ToFloat(y[at + i2]));
        }
      }
    }
  }
}

// A bfloat16 tensor's values as their bits (c10::BFloat16 is one uint16_t).
uint16_t* Bits(const torch::Tensor& t) {
  return reinterpret_cast<uint16_t*>(t.data_ptr<c10::BFloat16>());
}

// One copy of each kernel per instruction set, picked at load time: the build targets the
// x86-64 baseline (the binaries run on AMD and Intel machines alike).
#define RILO_KERNEL_TARGETS [[gnu::target_clones("avx512f", "avx2", "default")]]

RILO_KERNEL_TARGETS void Forward(const Shape& s, float eps, const float* x, const float* y,
                                 const float* gamma, const float* beta, float* out,
                                 uint16_t* out_bf16, float* mean, float* rstd) {
  ForwardKernel(s, eps, x, y, gamma, beta, out, out_bf16, mean, rstd);
}
RILO_KERNEL_TARGETS void Forward(const Shape& s, float eps, const float* x, const uint16_t* y,
                                 const float* gamma, const float* beta, float* out,
                                 uint16_t* out_bf16, float* mean, float* rstd) {
  ForwardKernel(s, eps, x, y, gamma, beta, out, out_bf16, mean, rstd);
}
RILO_KERNEL_TARGETS void Backward(const Shape& s, const float* grad_out,
                                  const uint16_t* grad_out_bf16, const float* y, const float* out,
                                  const float* gamma, const float* mean, const float* rstd,
                                  float* grad_x, float* grad_y, float* grad_gamma,
                                  float* grad_beta) {
  BackwardKernel(s, grad_out, grad_out_bf16, y, out, gamma, mean, rstd, grad_x, grad_y, grad_gamma,
                 grad_beta);
}
RILO_KERNEL_TARGETS void Backward(const Shape& s, const float* grad_out,
                                  const uint16_t* grad_out_bf16, const uint16_t* y,
                                  const float* out, const float* gamma, const float* mean,
                                  const float* rstd, float* grad_x, uint16_t* grad_y,
                                  float* grad_gamma, float* grad_beta) {
  BackwardKernel(s, grad_out, grad_out_bf16, y, out, gamma, mean, rstd, grad_x, grad_y, grad_gamma,
                 grad_beta);
}

class ResidualNormReluFunction : public torch::autograd::Function<ResidualNormReluFunction> {
 public:
  static variable_list forward(AutogradContext* ctx, const torch::Tensor& x_in,
                               const torch::Tensor& y_in, const torch::Tensor& gamma_in,
                               const torch::Tensor& beta_in, int64_t groups, double eps,
                               bool bf16_copy) {
    const torch::Tensor x = x_in.contiguous();
    const torch::Tensor y = y_in.contiguous();
    const torch::Tensor gamma = gamma_in.contiguous();
    const torch::Tensor beta = beta_in.contiguous();
    const Shape s = ShapeOf(y, groups);
    torch::Tensor out = torch::empty_like(x);
    torch::Tensor out_bf16 =
        bf16_copy ? torch::empty(x.sizes(), x.options().dtype(torch::kBFloat16)) : torch::Tensor();
    torch::Tensor mean = torch::empty({s.n, groups}, x.options());
    torch::Tensor rstd = torch::empty({s.n, groups}, x.options());
    uint16_t* copy = bf16_copy ? Bits(out_bf16) : nullptr;
    if (y.scalar_type() == torch::kBFloat16) {
      Forward(s, static_cast<float>(eps), x.data_ptr<float>(), Bits(y), gamma.data_ptr<float>(),
              beta.data_ptr<float>(), out.data_ptr<float>(), copy, mean.data_ptr<float>(),
              rstd.data_ptr<float>());
    } else {
      Forward(s, static_cast<float>(eps), x.data_ptr<float>(), y.data_ptr<float>(),
              gamma.data_ptr<float>(), beta.data_ptr<float>(), out.data_ptr<float>(), copy,
              mean.data_ptr<float>(), rstd.data_ptr<float>());
    }
    ctx->save_for_backward({y, gamma, mean, rstd, out});
    ctx->saved_data["groups"] = groups;
    if (!bf16_copy) return {out};
    return {out, out_bf16};
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    const variable_list saved = ctx->get_saved_variables();
    const torch::Tensor& y = saved[0];
    const torch::Tensor& gamma = saved[1];
    const torch::Tensor& mean = saved[2];
    const torch::Tensor& rstd = saved[3];
    const torch::Tensor& out = saved[4];
    const int64_t groups = ctx->saved_data["groups"].toInt();
    const Shape s = ShapeOf(y, groups);
    const torch::Tensor grad_out = grads[0].defined() ? grads[0].contiguous() : torch::Tensor();
    const torch::Tensor grad_bf16 =
        grads.size() > 1 && grads[1].defined() ? grads[1].contiguous() : torch::Tensor();
    torch::Tensor grad_x = torch::empty_like(out);
    torch::Tensor grad_y = torch::empty_like(y);
    torch::Tensor grad_gamma = torch::zeros_like(gamma);
    torch::Tensor grad_beta = torch::zeros_like(gamma);
    const float* go = grad_out.defined() ? grad_out.data_ptr<float>() : nullptr;
    const uint16_t* gb = grad_bf16.defined() ? Bits(grad_bf16) : nullptr;
    if (y.scalar_type() == torch::kBFloat16) {
      Backward(s, go, gb, Bits(y), out.data_ptr<float>(), gamma.data_ptr<float>(),
               mean.data_ptr<float>(), rstd.data_ptr<float>(), grad_x.data_ptr<float>(),
               Bits(grad_y), grad_gamma.data_ptr<float>(), grad_beta.data_ptr<float>());
    } else {
      Backward(s, go, gb, y.data_ptr<float>(), out.data_ptr<float>(), gamma.data_ptr<float>(),
               mean.data_ptr<float>(), rstd.data_ptr<float>(), grad_x.data_ptr<float>(),
               grad_y.data_ptr<float>(), grad_gamma.data_ptr<float>(), grad_beta.data_ptr<float>());
    }
    return {grad_x,          grad_y,          grad_gamma,     grad_beta,
            torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

std::vector<torch::Tensor> ResidualNormRelu(const torch::Tensor& x, const torch::Tensor& y,
                                            const torch::Tensor& gamma, const torch::Tensor& beta,
                                            int64_t groups, double eps, bool bf16_copy) {
  RILO_CHECK_EQ(x.dim(), 4);
  RILO_CHECK(x.sizes() == y.sizes()) << "x " << x.sizes() << " and y " << y.sizes();
  RILO_CHECK(x.scalar_type() == torch::kFloat32) << "x must be float32";
  RILO_CHECK(y.scalar_type() == torch::kFloat32 || y.scalar_type() == torch::kBFloat16)
      << "y must be float32 or bfloat16";
  RILO_CHECK(groups >= 1 && x.size(1) % groups == 0)
      << x.size(1) << " channels in " << groups << " groups";
  RILO_CHECK_EQ(gamma.numel(), x.size(1));
  RILO_CHECK_EQ(beta.numel(), x.size(1));
  return ResidualNormReluFunction::apply(x, y, gamma, beta, groups, eps, bf16_copy);
}

}  // namespace rilo::model
