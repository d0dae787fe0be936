#include "model/weights.h"

#include <gtest/gtest.h>

#include <limits>

#include "common/error.h"
#include "model/policy_network.h"
#include "model/test_networks.h"

namespace rilo::model {
namespace {

PolicyNetworkConfig Tiny() { return testing::TinyNetwork(5, 4); }

torch::Tensor Forward(PolicyNetwork& net, const torch::Tensor& maps, const torch::Tensor& f) {
  torch::NoGradGuard no_grad;
  RecurrentState none;
  return net->Step(maps, f, &none).logits;
}

TEST(WeightsTest, RoundTripMakesTwoNetworksIdentical) {
  torch::manual_seed(1);
  PolicyNetwork a(Tiny());
  torch::manual_seed(2);
  PolicyNetwork b(Tiny());
  const torch::Tensor maps = torch::randint(-1, 4, {3, 5, 5}).to(torch::kFloat32);
  const torch::Tensor f = torch::rand({3, 3});
  ASSERT_FALSE(torch::allclose(Forward(a, maps, f), Forward(b, maps, f)));
  PolicyUpdate update;
  SaveWeights(*a, &update);
  LoadWeights(update, b.ptr().get());
  EXPECT_TRUE(torch::equal(Forward(a, maps, f), Forward(b, maps, f)));
}

TEST(WeightsTest, MismatchesAreRefusedAndLeaveTheNetworkUntouched) {
  torch::manual_seed(3);
  PolicyNetwork a(Tiny());
  PolicyNetworkConfig wider = Tiny();
  wider.hidden = 32;
  PolicyNetwork other(wider);
  PolicyUpdate update;
  SaveWeights(*other, &update);
  const torch::Tensor maps = torch::zeros({1, 5, 5});
  const torch::Tensor f = torch::zeros({1, 3});
  const torch::Tensor before = Forward(a, maps, f);
  try {
    LoadWeights(update, a.ptr().get());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hidden.weight"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(torch::equal(before, Forward(a, maps, f)));

  PolicyUpdate poisoned;
  SaveWeights(*a, &poisoned);
  std::string* data = poisoned.mutable_tensors(0)->mutable_data();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(data->data(), &nan, sizeof nan);
  EXPECT_THROW(LoadWeights(poisoned, a.ptr().get()), InputError);
  EXPECT_TRUE(torch::equal(before, Forward(a, maps, f)));
}

}  // namespace
}  // namespace rilo::model
