#include "model/conv3x3.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/compute_threads.h"

namespace rilo::model {
namespace {

struct Case {
  int64_t n, cin, cout, h, w;
  bool input_grad;
};

void ExpectClose(const torch::Tensor& got, const torch::Tensor& want, const std::string& what) {
  ASSERT_TRUE(got.defined()) << what;
  ASSERT_EQ(got.sizes(), want.sizes()) << what;
  const double difference =
      (got.to(torch::kFloat64) - want.to(torch::kFloat64)).abs().max().item<double>();
  const double scale = want.to(torch::kFloat64).abs().max().item<double>();
  EXPECT_LT(difference, 2e-5 * std::max(1.0, scale)) << what << ": off by " << difference;
}

// The kernel's output and gradients against LibTorch's conv2d on the same operands, with a
// loss that weighs every output differently.
void ExpectMatchesLibTorch(const Case& c, const std::string& kernel) {
  const std::string what = kernel + " " + std::to_string(c.n) + "x" + std::to_string(c.cin) + "->" +
                           std::to_string(c.cout) + " on " + std::to_string(c.h) + "x" +
                           std::to_string(c.w);
  torch::manual_seed(11);
  const torch::Tensor x = torch::randn({c.n, c.cin, c.h, c.w}).requires_grad_(c.input_grad);
  const torch::Tensor weight = (torch::randn({c.cout, c.cin, 3, 3}) * 0.3).requires_grad_(true);
  const torch::Tensor bias = torch::randn({c.cout}).requires_grad_(true);
  const torch::Tensor loss_weights = torch::randn({c.n, c.cout, c.h, c.w});
  ASSERT_TRUE(Conv3x3KernelApplies(x, weight, bias)) << what;

  const torch::Tensor want = torch::conv2d(x, weight, bias, 1, 1);
  const torch::Tensor got = Conv3x3(x, weight, bias);
  ExpectClose(got, want, what + ": output");

  std::vector<torch::Tensor> inputs = {weight, bias};
  if (c.input_grad) inputs.push_back(x);
  const auto want_grads = torch::autograd::grad({(want * loss_weights).sum()}, inputs);
  const auto got_grads = torch::autograd::grad({(got * loss_weights).sum()}, inputs);
  const char* names[] = {"grad weight", "grad bias", "grad x"};
  for (size_t i = 0; i < inputs.size(); ++i) {
    ExpectClose(got_grads[i], want_grads[i], what + ": " + names[i]);
  }
}

// Every version of the kernel this CPU can run, and the default choice.
std::vector<std::pair<Conv3x3Kernel, std::string>> RunnableKernels() {
  std::vector<std::pair<Conv3x3Kernel, std::string>> kernels = {
      {Conv3x3Kernel::kKernel, "widest"}, {Conv3x3Kernel::kBaseline, "baseline"}};
  if (SetConv3x3Kernel(Conv3x3Kernel::kAvx2)) kernels.push_back({Conv3x3Kernel::kAvx2, "avx2"});
  SetConv3x3Kernel(Conv3x3Kernel::kDefault);
  return kernels;
}

TEST(Conv3x3Test, MatchesLibTorchsConvolutionAndGradients) {
  UseOneComputeThread();
  const std::vector<Case> cases = {
      {6, 16, 16, 13, 13, true},  // the encoder's residual layers
      {5, 3, 16, 9, 9, false},    // its first layer on the input planes
      {4, 8, 8, 7, 11, true},     // D's default width, a map that is not square
      {3, 1, 8, 5, 4, false},     // the paper's one-plane input
      {2, 16, 16, 1, 1, true},    // one cell: every tap but the centre reads the border
      {3, 16, 16, 2, 40, true},   // more positions than a register block
      {2, 3, 13, 6, 5, true},     // channel counts that fill no block, with an input gradient
      {2, 32, 5, 13, 13, true},   // more input than output channels
  };
  for (const auto& [kernel, name] : RunnableKernels()) {
    ASSERT_TRUE(SetConv3x3Kernel(kernel));
    for (const Case& c : cases) ExpectMatchesLibTorch(c, name);
  }
  SetConv3x3Kernel(Conv3x3Kernel::kDefault);
}

TEST(Conv3x3Test, FallsBackToLibTorchWhereTheKernelDoesNotApply) {
  UseOneComputeThread();
  torch::manual_seed(2);
  const torch::Tensor planes = torch::randn({2, 3, 5, 5});
  const torch::Tensor weight = torch::randn({16, 3, 3, 3});
  const torch::Tensor bias = torch::randn({16});
  ASSERT_TRUE(SetConv3x3Kernel(Conv3x3Kernel::kKernel));
  EXPECT_TRUE(Conv3x3KernelApplies(planes, weight, bias));
  EXPECT_FALSE(Conv3x3KernelApplies(planes.to(torch::kFloat64), weight.to(torch::kFloat64),
                                    bias.to(torch::kFloat64)));
  EXPECT_FALSE(Conv3x3KernelApplies(planes, torch::randn({16, 3, 5, 5}), bias));
  EXPECT_FALSE(Conv3x3KernelApplies(planes, torch::randn({16, 4, 3, 3}), bias));
  EXPECT_FALSE(Conv3x3KernelApplies(planes, weight, torch::Tensor()));

  // The default leaves 16 channels and more to oneDNN (faster there) and takes 12 and fewer.
  ASSERT_TRUE(SetConv3x3Kernel(Conv3x3Kernel::kDefault));
  EXPECT_FALSE(Conv3x3KernelApplies(planes, weight, bias));
  EXPECT_TRUE(Conv3x3KernelApplies(planes, weight.slice(0, 0, 12), bias.slice(0, 0, 12)));
  ASSERT_TRUE(SetConv3x3Kernel(Conv3x3Kernel::kKernel));
  EXPECT_TRUE(Conv3x3KernelApplies(planes, weight, bias));
  ASSERT_TRUE(SetConv3x3Kernel(Conv3x3Kernel::kLibTorch));
  EXPECT_FALSE(Conv3x3KernelApplies(planes, weight.slice(0, 0, 8), bias.slice(0, 0, 8)));
  ExpectClose(Conv3x3(planes, weight, bias), torch::conv2d(planes, weight, bias, 1, 1),
              "kLibTorch output");
  SetConv3x3Kernel(Conv3x3Kernel::kDefault);
}

TEST(Conv3x3Test, AnEmptyBatchGivesAnEmptyOutput) {
  ASSERT_TRUE(SetConv3x3Kernel(Conv3x3Kernel::kKernel));
  const torch::Tensor x = torch::zeros({0, 16, 13, 13});
  const torch::Tensor y = Conv3x3(x, torch::zeros({16, 16, 3, 3}), torch::zeros({16}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{0, 16, 13, 13}));
  SetConv3x3Kernel(Conv3x3Kernel::kDefault);
}

}  // namespace
}  // namespace rilo::model
