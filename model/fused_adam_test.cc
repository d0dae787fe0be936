#include "model/fused_adam.h"

#include <gtest/gtest.h>

#include <torch/torch.h>

#include <sstream>
#include <vector>

namespace rilo::model {
namespace {

// Parameters of several shapes, one of them a non-contiguous view (LibTorch's update path).
std::vector<torch::Tensor> Parameters(uint64_t seed) {
  torch::manual_seed(static_cast<int64_t>(seed));
  std::vector<torch::Tensor> params = {torch::randn({257, 33}), torch::randn({7}),
                                       torch::randn({5, 9}).t(), torch::randn({1})};
  for (torch::Tensor& p : params) p.set_requires_grad(true);
  return params;
}

// Gives every parameter the same pseudo-random gradient for `step` in both copies.
void SetGradients(std::vector<torch::Tensor>& params, int step) {
  torch::manual_seed(1000 + step);
  for (torch::Tensor& p : params) p.mutable_grad() = torch::randn_like(p) * (1.0 + step % 3);
}

double MaxDifference(const std::vector<torch::Tensor>& a, const std::vector<torch::Tensor>& b) {
  double most = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    most = std::max(most, (a[i] - b[i]).abs().max().item<double>());
  }
  return most;
}

std::vector<torch::Tensor> Detached(const std::vector<torch::Tensor>& params) {
  std::vector<torch::Tensor> out;
  for (const torch::Tensor& p : params) out.push_back(p.detach().clone());
  return out;
}

template <typename Optimizer>
std::vector<torch::Tensor> Train(const torch::optim::AdamOptions& options, int steps) {
  std::vector<torch::Tensor> params = Parameters(7);
  Optimizer optimizer(params, options);
  for (int step = 0; step < steps; ++step) {
    SetGradients(params, step);
    optimizer.step();
  }
  return Detached(params);
}

TEST(FusedAdamTest, MatchesLibTorchsAdam) {
  const std::vector<torch::Tensor> start = Detached(Parameters(7));
  for (double lr : {1e-3, 1e-1}) {
    torch::optim::AdamOptions options(lr);
    options.betas({0.8, 0.99});
    options.eps(1e-6);
    const std::vector<torch::Tensor> fused = Train<FusedAdam>(options, 40);
    const std::vector<torch::Tensor> reference = Train<torch::optim::Adam>(options, 40);
    EXPECT_GT(MaxDifference(reference, start), lr) << "lr " << lr << ": the steps moved nothing";
    // Parameters near 4 have an ulp of 5e-7: a few ulps of rounding apart over 40 steps, and
    // far below a wrong update's error (a missing bias correction alone is about lr).
    EXPECT_LT(MaxDifference(fused, reference), 1e-5) << "lr " << lr;
  }
}

TEST(FusedAdamTest, OptionsItDoesNotFuseTakeLibTorchsUpdate) {
  torch::optim::AdamOptions options(1e-2);
  options.weight_decay(0.1);
  EXPECT_LT(MaxDifference(Train<FusedAdam>(options, 10), Train<torch::optim::Adam>(options, 10)),
            1e-7);
  options.weight_decay(0).amsgrad(true);
  EXPECT_LT(MaxDifference(Train<FusedAdam>(options, 10), Train<torch::optim::Adam>(options, 10)),
            1e-7);
}

// The state is LibTorch's: a checkpoint of one loads into the other and they go on alike.
TEST(FusedAdamTest, CheckpointsMoveBetweenItAndLibTorchsAdam) {
  const torch::optim::AdamOptions options(1e-2);
  std::vector<torch::Tensor> a = Parameters(7);
  FusedAdam fused(a, options);
  for (int step = 0; step < 5; ++step) {
    SetGradients(a, step);
    fused.step();
  }
  torch::serialize::OutputArchive out;
  fused.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);

  std::vector<torch::Tensor> b = Parameters(7);
  {
    torch::NoGradGuard no_grad;
    for (size_t i = 0; i < a.size(); ++i) b[i].copy_(a[i]);
  }
  torch::optim::Adam reference(b, options);
  torch::serialize::InputArchive in;
  std::istringstream read(bytes.str());
  in.load_from(read);
  reference.load(in);
  for (int step = 5; step < 10; ++step) {
    SetGradients(a, step);
    fused.step();
    SetGradients(b, step);
    reference.step();
  }
  EXPECT_LT(MaxDifference(a, b), 1e-6);
  // Had the moments not loaded, Adam's first step after a load would move by lr per element.
  const auto& state = static_cast<const torch::optim::AdamParamState&>(
      *reference.state().at(c10::guts::to_string(b[0].unsafeGetTensorImpl())));
  EXPECT_EQ(state.step(), 10);
}

}  // namespace
}  // namespace rilo::model
