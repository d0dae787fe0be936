#include "learner/returns.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rilo::learner {
namespace {

torch::Tensor T2(std::initializer_list<float> values, int64_t t, int64_t b) {
  return torch::tensor(std::vector<float>(values)).view({t, b});
}

void ExpectNear(const torch::Tensor& got, std::initializer_list<float> want, double tol = 1e-5) {
  const torch::Tensor flat = got.contiguous().view(-1);
  ASSERT_EQ(flat.numel(), static_cast<int64_t>(want.size()));
  int64_t i = 0;
  for (float w : want) {
    EXPECT_NEAR(flat[i].item<float>(), w, tol) << "element " << i;
    ++i;
  }
}

// Batch of two episodes, columns: a success [0, 0, 1] and a trap [0, -1] padded to T = 3.
struct TwoEpisodes {
  torch::Tensor rewards = T2({0, 0, 0, -1, 1, 0}, 3, 2);
  torch::Tensor mask = T2({1, 1, 1, 1, 1, 0}, 3, 2);
};

TEST(ReturnsTest, DiscountedReturnsWithGammaPointNineAndTerminalEnds) {
  TwoEpisodes b;
  // Success: 0.81, 0.9, 1. Trap: -0.9, -1, then padding 0.
  ExpectNear(DiscountedReturns(b.rewards, b.mask, 0.9), {0.81f, -0.9f, 0.9f, -1.0f, 1.0f, 0.0f});
}

TEST(ReturnsTest, PaddingNeverLeaksIntoTheEpisodeBeforeIt) {
  // Garbage rewards on padded steps must not change anything.
  TwoEpisodes b;
  torch::Tensor dirty = b.rewards.clone();
  dirty[2][1] = 100.0f;
  ExpectNear(DiscountedReturns(dirty, b.mask, 0.9), {0.81f, -0.9f, 0.9f, -1.0f, 1.0f, 0.0f});
}

TEST(ReturnsTest, GeneralizedAdvantagesHandComputed) {
  // rewards [0, 1], values [0.5, 0.8], gamma 0.9, lambda 0.5:
  // delta_1 = 1 - 0.8 = 0.2; delta_0 = 0.9 * 0.8 - 0.5 = 0.22; A_1 = 0.2;
  // A_0 = 0.22 + 0.9 * 0.5 * 0.2 = 0.31.
  const torch::Tensor r = T2({0, 1}, 2, 1);
  const torch::Tensor v = T2({0.5f, 0.8f}, 2, 1);
  const torch::Tensor m = T2({1, 1}, 2, 1);
  ExpectNear(GeneralizedAdvantages(r, v, m, 0.9, 0.5), {0.31f, 0.2f});
  // lambda 1: returns minus values; lambda 0: one-step TD errors.
  ExpectNear(GeneralizedAdvantages(r, v, m, 0.9, 1.0), {0.9f - 0.5f, 1.0f - 0.8f});
  ExpectNear(GeneralizedAdvantages(r, v, m, 0.9, 0.0), {0.22f, 0.2f});
}

TEST(ReturnsTest, GeneralizedAdvantagesIgnoreValuesPastTheEnd) {
  TwoEpisodes b;
  torch::Tensor values = T2({0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 99.0f}, 3, 2);
  const torch::Tensor a = GeneralizedAdvantages(b.rewards, values, b.mask, 0.9, 1.0);
  const torch::Tensor g = DiscountedReturns(b.rewards, b.mask, 0.9);
  EXPECT_TRUE(torch::allclose(a, (g - values) * b.mask, 1e-5, 1e-6));
}

TEST(VTraceTest, OnPolicyTargetsAreTheDiscountedReturns) {
  TwoEpisodes b;
  const torch::Tensor values = T2({0.3f, -0.2f, 0.6f, 0.1f, 0.7f, 5.0f}, 3, 2);
  const VTraceTargets vt = VTrace(torch::zeros({3, 2}), b.rewards, values, b.mask, 0.9);
  const torch::Tensor g = DiscountedReturns(b.rewards, b.mask, 0.9);
  EXPECT_TRUE(torch::allclose(vt.vs, g, 1e-5, 1e-6));
  // pg advantage = r_t + gamma vs_{t+1} - V_t = G_t - V_t on-policy.
  EXPECT_TRUE(torch::allclose(vt.pg_advantages, (g - values) * b.mask, 1e-5, 1e-6));
}

TEST(VTraceTest, OffPolicyHandComputed) {
  // rewards [0, 1], values [0.5, 0.8], pi/mu = [2, 0.5], gamma 0.9, rho_bar = c_bar = 1:
  // rho = c = [1, 0.5]
  // t = 1: delta = 0.5 (1 - 0.8) = 0.1, vs_1 = 0.8 + 0.1 = 0.9
  // t = 0: delta = 1 (0.9 * 0.8 - 0.5) = 0.22, vs_0 = 0.5 + 0.22 + 0.9 * 1 * 0.1 = 0.81
  // pg_0 = 1 (0 + 0.9 * 0.9 - 0.5) = 0.31, pg_1 = 0.5 (1 - 0.8) = 0.1
  const torch::Tensor log_rhos = T2({std::log(2.0f), std::log(0.5f)}, 2, 1);
  const VTraceTargets vt =
      VTrace(log_rhos, T2({0, 1}, 2, 1), T2({0.5f, 0.8f}, 2, 1), T2({1, 1}, 2, 1), 0.9);
  ExpectNear(vt.vs, {0.81f, 0.9f});
  ExpectNear(vt.pg_advantages, {0.31f, 0.1f});
}

TEST(VTraceTest, AWindowIsBootstrappedWhereTheEpisodeGoesOn) {
  // Column 0 goes on past the window: rewards [0, 0.5], values [0.5, 0.8], bootstrap 1,
  // on-policy, gamma 0.9:
  // t = 1: vs_1 = 0.5 + 0.9 * 1 = 1.4 (pg 0.6); t = 0: vs_0 = 0.9 * 1.4 = 1.26 (pg 0.76).
  // Column 1 ends inside it (reward 1 after one step, bootstrap 0): vs_0 = 1, pg 0.7.
  const torch::Tensor rewards = T2({0, 1, 0.5f, 0}, 2, 2);
  const torch::Tensor values = T2({0.5f, 0.3f, 0.8f, 9.0f}, 2, 2);
  const torch::Tensor mask = T2({1, 1, 1, 0}, 2, 2);
  const torch::Tensor bootstrap = torch::tensor({1.0f, 0.0f});
  const VTraceTargets vt =
      VTrace(torch::zeros({2, 2}), rewards, values, mask, 0.9, 1.0, 1.0, 1.0, bootstrap);
  ExpectNear(vt.vs, {1.26f, 1.0f, 1.4f, 0.0f});
  ExpectNear(vt.pg_advantages, {0.76f, 0.7f, 0.6f, 0.0f});
  // Without the bootstrap the window's end is terminal.
  const VTraceTargets cut = VTrace(torch::zeros({2, 2}), rewards, values, mask, 0.9);
  ExpectNear(cut.vs, {0.45f, 1.0f, 0.5f, 0.0f});
}

TEST(VTraceTest, TruncationBarsLimitTheCorrection) {
  // With rho_bar = c_bar = 0 the targets collapse to the values themselves.
  const torch::Tensor values = T2({0.5f, 0.8f}, 2, 1);
  const VTraceTargets vt =
      VTrace(torch::zeros({2, 1}), T2({0, 1}, 2, 1), values, T2({1, 1}, 2, 1), 0.9, 0.0, 0.0);
  ExpectNear(vt.vs, {0.5f, 0.8f});
  ExpectNear(vt.pg_advantages, {0.0f, 0.0f});
}

}  // namespace
}  // namespace rilo::learner
