#include "model/policy_network.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "model/compute_threads.h"
#include "model/test_networks.h"

namespace rilo::model {
namespace {

PolicyNetworkConfig Small(HeadKind head) {
  PolicyNetworkConfig c = testing::TinyNetwork(5, 8, 8, head);
  c.norm_groups = 4;
  return c;
}

// Maps in the paper's encoding: border traps, an agent and a goal.
torch::Tensor RandomMaps(int64_t n, int64_t h, int64_t w) {
  torch::Tensor maps = torch::zeros({n, h, w});
  maps.index_put_({torch::indexing::Slice(), 0}, -1.0f);
  maps.index_put_({torch::indexing::Slice(), torch::indexing::Slice(), 0}, -1.0f);
  for (int64_t i = 0; i < n; ++i) {
    maps[i][1 + i % (h - 2)][1 + (i / 2) % (w - 2)] = 2.0f;
    maps[i][h - 2][w - 2] = 3.0f;
  }
  return maps;
}

TEST(PolicyNetworkTest, ShapesThroughBothHeads) {
  torch::manual_seed(1);
  for (HeadKind head : {HeadKind::kFeedForward, HeadKind::kLstm}) {
    PolicyNetwork net(Small(head));
    RecurrentState state = net->InitialState(6);
    const PolicyOutput out = net->Step(RandomMaps(6, 5, 5), torch::rand({6, 3}), &state);
    EXPECT_EQ(out.logits.sizes(), (std::vector<int64_t>{6, 8}));
    EXPECT_EQ(out.values.sizes(), (std::vector<int64_t>{6}));
    const PolicyOutput seq =
        net->Sequence(RandomMaps(12, 5, 5).view({4, 3, 5, 5}), torch::rand({4, 3, 3}));
    EXPECT_EQ(seq.logits.sizes(), (std::vector<int64_t>{4, 3, 8}));
    EXPECT_EQ(seq.values.sizes(), (std::vector<int64_t>{4, 3}));
    EXPECT_EQ(net->encoding_size(), 8 * 5 * 5 + 3);
  }
}

TEST(PolicyNetworkTest, LstmCarriesStateAcrossStepsAndSequencesStartFromZero) {
  torch::manual_seed(2);
  PolicyNetwork net(Small(HeadKind::kLstm));
  torch::NoGradGuard no_grad;
  const torch::Tensor maps = RandomMaps(4, 5, 5).view({4, 1, 5, 5});
  const torch::Tensor features = torch::rand({4, 1, 3});
  // Stepping from a zero state reproduces the sequence pass exactly.
  RecurrentState state = net->InitialState(1);
  const PolicyOutput seq = net->Sequence(maps, features);
  for (int64_t t = 0; t < 4; ++t) {
    const PolicyOutput step = net->Step(maps[t], features[t], &state);
    EXPECT_TRUE(torch::allclose(step.logits, seq.logits[t], 1e-5, 1e-6)) << t;
  }
  // The same input in a different state gives a different output: memory is used.
  RecurrentState fresh = net->InitialState(1);
  const PolicyOutput again = net->Step(maps[3], features[3], &fresh);
  EXPECT_FALSE(torch::allclose(again.logits, seq.logits[3], 1e-4, 1e-5));
  // A sequence in a batch does not depend on its neighbours (each starts from zero).
  const torch::Tensor pair_maps = torch::cat({maps, RandomMaps(4, 5, 5).view({4, 1, 5, 5})}, 1);
  const torch::Tensor pair_features = torch::cat({features, torch::rand({4, 1, 3})}, 1);
  const PolicyOutput pair = net->Sequence(pair_maps, pair_features);
  EXPECT_TRUE(torch::allclose(pair.logits.select(1, 0), seq.logits.select(1, 0), 1e-5, 1e-6));
  // Run in two pieces with the state carried, the sequence gives the whole pass's outputs;
  // the second piece from a zero state does not.
  RecurrentState carried = net->InitialState(1);
  const PolicyOutput first = net->Sequence(maps.slice(0, 0, 3), features.slice(0, 0, 3), &carried);
  const PolicyOutput second = net->Sequence(maps.slice(0, 3), features.slice(0, 3), &carried);
  EXPECT_TRUE(torch::allclose(first.logits, seq.logits.slice(0, 0, 3), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(second.logits, seq.logits.slice(0, 3), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(second.values, seq.values.slice(0, 3), 1e-5, 1e-6));
  const PolicyOutput cold = net->Sequence(maps.slice(0, 3), features.slice(0, 3));
  EXPECT_FALSE(torch::allclose(cold.logits, seq.logits.slice(0, 3), 1e-4, 1e-5));
}

TEST(PolicyNetworkTest, EveryFeatureReachesTheOutputIncludingTheTauBit) {
  torch::manual_seed(3);
  PolicyNetwork net(Small(HeadKind::kFeedForward));
  const torch::Tensor features = torch::rand({2, 3}).requires_grad_(true);
  RecurrentState none;
  const PolicyOutput out = net->Step(RandomMaps(2, 5, 5), features, &none);
  (out.logits.sum() + out.values.sum()).backward();
  for (int f = 0; f < 3; ++f) {
    EXPECT_GT(features.grad().select(1, f).abs().sum().item<float>(), 0.0f) << f;
  }
}

TEST(PolicyNetworkTest, InputEncodingsSeeTrapsAgentAndGoal) {
  for (InputEncoding input : {InputEncoding::kPaper, InputEncoding::kPlanes}) {
    torch::manual_seed(4);
    PolicyNetworkConfig c = Small(HeadKind::kFeedForward);
    c.input = input;
    PolicyNetwork net(c);
    torch::NoGradGuard no_grad;
    const torch::Tensor maps = RandomMaps(1, 5, 5);
    torch::Tensor moved = maps.clone();
    moved[0][1][1] = 0.0f;
    moved[0][2][2] = 2.0f;
    const torch::Tensor f = torch::rand({1, 3});
    RecurrentState none;
    EXPECT_FALSE(
        torch::allclose(net->Step(maps, f, &none).logits, net->Step(moved, f, &none).logits));
  }
}

TEST(PolicyNetworkTest, BadSizesAreRefusedNamingTheField) {
  PolicyNetworkConfig c = Small(HeadKind::kFeedForward);
  c.norm_groups = 3;  // 8 channels are not divisible by 3
  try {
    PolicyNetwork net(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("norm_groups = 3"), std::string::npos) << e.what();
  }
}

TEST(PolicyNetworkTest, MultiplyAddsMatchTheLayerSizes) {
  PolicyNetworkConfig c = Small(HeadKind::kFeedForward);
  // conv0: 25 cells * 8 out * 3 in * 9; four 8->8 convs; FC (200 + 3) * 32; heads 32 * 9.
  const int64_t expected = 25 * 8 * 3 * 9 + 4 * 25 * 8 * 8 * 9 + 203 * 32 + 32 * 9;
  EXPECT_EQ(MultiplyAddsPerState(c), expected);
}

// The bf16 encoder computes what the fp32 one does, to bf16's rounding: the same weights give
// logits, values and gradients within a few percent of their scale. (Convolutions of fp32
// weights cast with a wrong layout, or a missed bf16 copy between layers, miss by far more.)
TEST(PolicyNetworkTest, Bf16ConvolutionsMatchFp32ToBf16Rounding) {
  if (!CpuHasBf16Compute()) GTEST_SKIP() << "this CPU has no bf16 arithmetic";
  UseOneComputeThread();
  torch::manual_seed(4);
  PolicyNetworkConfig config = testing::TinyNetwork(7, 4, 16);
  config.norm_groups = 4;
  PolicyNetwork fp32(config);
  config.precision = Precision::kBFloat16;
  PolicyNetwork bf16(config);
  {
    torch::NoGradGuard no_grad;
    const auto from = fp32->parameters();
    const auto to = bf16->parameters();
    for (size_t i = 0; i < from.size(); ++i) to[i].copy_(from[i]);
  }
  const torch::Tensor maps = torch::randint(-1, 4, {32, 7, 7}).to(torch::kFloat32);
  const torch::Tensor features = torch::rand({32, 3});
  RecurrentState none;
  const PolicyOutput a = fp32->Step(maps, features, &none);
  const PolicyOutput b = bf16->Step(maps, features, &none);
  auto relative = [](const torch::Tensor& x, const torch::Tensor& y) {
    return ((x - y).abs().max() / y.abs().max().clamp_min(1e-6)).item<double>();
  };
  EXPECT_LT(relative(b.values, a.values), 0.05);
  const torch::Tensor encoding_a = fp32->Encode(maps, features);
  const torch::Tensor encoding_b = bf16->Encode(maps, features);
  EXPECT_LT(relative(encoding_b, encoding_a), 0.05);
  EXPECT_GT(encoding_a.abs().max().item<double>(), 0.1);  // not all zero
  (a.values.sum() + a.logits.logsumexp(-1).sum()).backward();
  (b.values.sum() + b.logits.logsumexp(-1).sum()).backward();
  const auto ga = fp32->named_parameters();
  const auto gb = bf16->named_parameters();
  for (const auto& item : ga) {
    const torch::Tensor& grad_b = gb[item.key()].grad();
    ASSERT_TRUE(grad_b.defined()) << item.key();
    EXPECT_LT(relative(grad_b, item.value().grad()), 0.1) << item.key();
  }
}

}  // namespace
}  // namespace rilo::model
