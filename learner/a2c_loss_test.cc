#include "learner/a2c_loss.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rilo::learner {
namespace {

// One state, three actions, action 0 taken.
struct Toy {
  torch::Tensor logits = torch::tensor({0.2f, -0.1f, 0.4f}).view({1, 1, 3}).requires_grad_(true);
  torch::Tensor values = torch::zeros({1, 1}).requires_grad_(true);
  torch::Tensor actions = torch::zeros({1, 1}, torch::kInt64);
  torch::Tensor mask = torch::ones({1, 1});
};

A2CLossOptions PolicyOnly() {
  A2CLossOptions o;
  o.value_coef = 0;
  o.entropy_coef = 0;
  return o;
}

TEST(A2CLossTest, PositiveAdvantageRaisesTheTakenActionNegativeLowersIt) {
  for (float advantage : {1.0f, -1.0f}) {
    Toy toy;
    const auto terms = A2CLoss(toy.logits, toy.values, toy.actions, torch::full({1, 1}, advantage),
                               torch::zeros({1, 1}), toy.mask, PolicyOnly());
    terms.total.backward();
    const float before = torch::softmax(toy.logits.detach(), -1)[0][0][0].item<float>();
    const torch::Tensor stepped = toy.logits.detach() - 0.5 * toy.logits.grad();
    const float after = torch::softmax(stepped, -1)[0][0][0].item<float>();
    if (advantage > 0) {
      EXPECT_GT(after, before);
    } else {
      EXPECT_LT(after, before);
    }
    // d(-A log pi(a)) / d logit_a = -A (1 - pi(a)).
    EXPECT_NEAR(toy.logits.grad()[0][0][0].item<float>(), -advantage * (1 - before), 1e-5);
  }
}

TEST(A2CLossTest, ValueLossPullsTheValueTowardItsTargetAndIsHuberBeyondDelta) {
  Toy toy;
  A2CLossOptions o;
  o.entropy_coef = 0;
  o.value_coef = 1;
  o.huber_delta = 1.0;
  const auto near = A2CLoss(toy.logits, toy.values, toy.actions, torch::zeros({1, 1}),
                            torch::full({1, 1}, 0.5f), toy.mask, o);
  EXPECT_NEAR(near.value.item<float>(), 0.5 * 0.25, 1e-6);  // 0.5 e^2 inside delta
  near.total.backward();
  EXPECT_LT(toy.values.grad().item<float>(), 0.0f);  // descent raises v toward 0.5

  Toy far_toy;
  const auto far = A2CLoss(far_toy.logits, far_toy.values, far_toy.actions, torch::zeros({1, 1}),
                           torch::full({1, 1}, 3.0f), far_toy.mask, o);
  EXPECT_NEAR(far.value.item<float>(), 1.0 * (3.0 - 0.5), 1e-6);  // linear beyond delta
}

TEST(A2CLossTest, EntropyBonusPushesTowardUniform) {
  Toy toy;
  A2CLossOptions o;
  o.value_coef = 0;
  o.entropy_coef = 1;
  const auto terms = A2CLoss(toy.logits, toy.values, toy.actions, torch::zeros({1, 1}),
                             torch::zeros({1, 1}), toy.mask, o);
  const torch::Tensor p = torch::softmax(toy.logits.detach(), -1);
  EXPECT_NEAR(terms.entropy.item<float>(), -(p * p.log()).sum().item<float>(), 1e-6);
  terms.total.backward();
  const torch::Tensor stepped = toy.logits.detach() - 0.5 * toy.logits.grad();
  EXPECT_LT(torch::softmax(stepped, -1).max().item<float>(), p.max().item<float>());
}

TEST(A2CLossTest, PaddedStepsContributeNothing) {
  const torch::Tensor logits = torch::randn({2, 1, 3}).requires_grad_(true);
  const torch::Tensor values = torch::randn({2, 1}).requires_grad_(true);
  const torch::Tensor actions = torch::zeros({2, 1}, torch::kInt64);
  const torch::Tensor mask = torch::tensor({1.0f, 0.0f}).view({2, 1});
  const auto terms = A2CLoss(logits, values, actions, torch::ones({2, 1}), torch::ones({2, 1}),
                             mask, A2CLossOptions{});
  terms.total.backward();
  EXPECT_EQ(logits.grad()[1].abs().sum().item<float>(), 0.0f);
  EXPECT_EQ(values.grad()[1].abs().sum().item<float>(), 0.0f);
}

TEST(A2CLossTest, BehaviourLogProbsMixEpsilon) {
  // pi = softmax([0, 0, 0, log 4 + log... ]): use logits giving pi(a0) = 0.5 over K = 4.
  const torch::Tensor logits = torch::tensor({std::log(3.0f), 0.0f, 0.0f, 0.0f}).view({1, 1, 4});
  const torch::Tensor a0 = torch::zeros({1, 1}, torch::kInt64);
  EXPECT_NEAR(BehaviourLogProbs(logits, a0, 0.0).item<float>(), std::log(0.5), 1e-6);
  EXPECT_NEAR(BehaviourLogProbs(logits, a0, 0.05).item<float>(), std::log(0.95 * 0.5 + 0.05 / 4),
              1e-6);
}

}  // namespace
}  // namespace rilo::learner
