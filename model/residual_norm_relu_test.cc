#include "model/residual_norm_relu.h"

#include <gtest/gtest.h>

#include "model/compute_threads.h"

namespace rilo::model {
namespace {

struct Inputs {
  torch::Tensor x, y, gamma, beta;
};

Inputs RandomInputs(torch::ScalarType y_type) {
  torch::manual_seed(3);
  Inputs in;
  in.x = torch::randn({5, 8, 6, 7}).requires_grad_(true);
  // Channels with their own offsets and scales, as a convolution's outputs have.
  in.y = (torch::randn({5, 8, 6, 7}) * torch::rand({1, 8, 1, 1}) * 3 + torch::randn({1, 8, 1, 1}))
             .to(y_type)
             .requires_grad_(true);
  in.gamma = (torch::rand({8}) + 0.5).requires_grad_(true);
  in.beta = torch::randn({8}).requires_grad_(true);
  return in;
}

// LibTorch's composite of the same step.
torch::Tensor Composite(const Inputs& in) {
  return torch::relu(in.x + torch::group_norm(in.y.to(torch::kFloat32), 4, in.gamma, in.beta));
}

std::vector<torch::Tensor> Gradients(const Inputs& in, const torch::Tensor& loss) {
  return torch::autograd::grad({loss}, {in.x, in.y, in.gamma, in.beta});
}

void ExpectClose(const torch::Tensor& a, const torch::Tensor& b, double tolerance,
                 const char* what) {
  const double difference =
      (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
  const double scale = b.to(torch::kFloat64).abs().max().item<double>();
  EXPECT_LT(difference, tolerance * std::max(1.0, scale)) << what;
}

TEST(ResidualNormReluTest, MatchesLibTorchsCompositeForwardAndBackward) {
  UseOneComputeThread();
  const Inputs in = RandomInputs(torch::kFloat32);
  const torch::Tensor weights = torch::randn({5, 8, 6, 7});  // a loss that weighs every output
  const torch::Tensor expected = Composite(in);
  const torch::Tensor out = ResidualNormRelu(in.x, in.y, in.gamma, in.beta, 4, 1e-5, false)[0];
  ExpectClose(out, expected, 1e-5, "out");
  EXPECT_GT((expected == 0).sum().item<int64_t>(), 100);  // the ReLU's mask is exercised
  const auto want = Gradients(in, (expected * weights).sum());
  const auto got = Gradients(in, (out * weights).sum());
  const char* names[] = {"grad x", "grad y", "grad gamma", "grad beta"};
  for (size_t i = 0; i < 4; ++i) ExpectClose(got[i], want[i], 1e-5, names[i]);
}

TEST(ResidualNormReluTest, Bf16InputAndCopyAddTheirGradients) {
  UseOneComputeThread();
  const Inputs in = RandomInputs(torch::kBFloat16);
  const torch::Tensor w1 = torch::randn({5, 8, 6, 7});
  const torch::Tensor w2 = torch::randn({5, 8, 6, 7});
  const torch::Tensor expected = Composite(in);
  const std::vector<torch::Tensor> outs =
      ResidualNormRelu(in.x, in.y, in.gamma, in.beta, 4, 1e-5, true);
  ASSERT_EQ(outs.size(), 2u);
  EXPECT_EQ(outs[1].scalar_type(), torch::kBFloat16);
  ExpectClose(outs[0], expected, 1e-5, "out");
  EXPECT_TRUE(torch::equal(outs[1], outs[0].to(torch::kBFloat16)));
  // Both outputs feed the loss: the composite's gradient is that of the sum of both uses.
  const auto want = Gradients(in, (expected * w1).sum() + (expected * w2).sum());
  const auto got = Gradients(in, (outs[0] * w1).sum() + (outs[1].to(torch::kFloat32) * w2).sum());
  // bf16 gradients of y and the bf16 copy's gradient: 8 bits of mantissa.
  ExpectClose(got[0], want[0], 2e-2, "grad x");
  ExpectClose(got[1], want[1], 2e-2, "grad y");
  ExpectClose(got[2], want[2], 2e-2, "grad gamma");
  ExpectClose(got[3], want[3], 2e-2, "grad beta");
}

TEST(ResidualNormReluTest, OneUsedOutputIsEnough) {
  const Inputs in = RandomInputs(torch::kBFloat16);
  const std::vector<torch::Tensor> outs =
      ResidualNormRelu(in.x, in.y, in.gamma, in.beta, 4, 1e-5, true);
  const auto got = Gradients(in, outs[1].to(torch::kFloat32).sum());  // the fp32 out unused
  const auto want = Gradients(in, Composite(in).sum());
  ExpectClose(got[0], want[0], 2e-2, "grad x");
  ExpectClose(got[3], want[3], 2e-2, "grad beta");
}

}  // namespace
}  // namespace rilo::model
