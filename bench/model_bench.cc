// Policy network tight loops, one intra-op thread: inference (what an actor does per step)
// and a training step (forward, backward, Adam; what the learner does per batch).
// items_per_second is states; GFLOP/s counts 2 FLOPs per multiply-add, 3x the forward for a
// training step (forward + backward). `conv`: the encoder's convolutions by LibTorch (0) or by
// model/conv3x3.h's kernel (1; rilo's default up to 12 channels), in one process for a
// side-by-side ratio.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <memory>

#include "bench/harness.h"
#include "model/compute_threads.h"
#include "model/conv3x3.h"
#include "model/fused_adam.h"
#include "model/policy_network.h"

namespace rilo::bench {
namespace {

model::PolicyNetworkConfig GridF(int channels, int64_t bf16 = 0) {
  model::PolicyNetworkConfig c;
  c.height = 13;
  c.width = 13;
  c.num_features = 3;
  c.num_actions = 8;
  c.channels = channels;
  c.norm_groups = channels >= 4 ? 4 : 0;
  c.hidden = 256;
  c.precision = bf16 != 0 ? model::Precision::kBFloat16 : model::Precision::kFloat32;
  return c;
}

// conv:0 LibTorch's convolutions, conv:1 the kernel's at every width.
model::Conv3x3Kernel ConvOf(int64_t arg) {
  return arg != 0 ? model::Conv3x3Kernel::kKernel : model::Conv3x3Kernel::kLibTorch;
}

torch::Tensor Maps(int64_t n) { return torch::randint(-1, 4, {n, 13, 13}).to(torch::kFloat32); }

void Inference(benchmark::State& state) {
  model::UseOneComputeThread();
  if (state.range(2) != 0 && !model::CpuHasBf16Compute()) {
    state.SkipWithError("this CPU has no bf16 arithmetic");
    return;
  }
  const int64_t batch = state.range(0);
  const model::PolicyNetworkConfig config = GridF(static_cast<int>(state.range(1)), state.range(2));
  const ConvChoice conv(ConvOf(state.range(3)));
  model::PolicyNetwork net(config);
  net->eval();
  const torch::Tensor maps = Maps(batch);
  const torch::Tensor features = torch::rand({batch, 3});
  torch::NoGradGuard no_grad;
  model::RecurrentState none;
  for (auto _ : state) benchmark::DoNotOptimize(net->Step(maps, features, &none).logits);
  state.SetItemsProcessed(state.iterations() * batch);
  state.counters["GFLOP/s"] = benchmark::Counter(
      2.0 * static_cast<double>(model::MultiplyAddsPerState(config) * batch) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate);
}

void TrainStep(benchmark::State& state) {
  model::UseOneComputeThread();
  if (state.range(2) != 0 && !model::CpuHasBf16Compute()) {
    state.SkipWithError("this CPU has no bf16 arithmetic");
    return;
  }
  const int64_t steps = 8;
  const int64_t batch = state.range(0) / steps;
  const model::PolicyNetworkConfig config = GridF(static_cast<int>(state.range(1)), state.range(2));
  const ConvChoice conv(ConvOf(state.range(3)));
  model::PolicyNetwork net(config);
  model::FusedAdam adam(net->parameters(), torch::optim::AdamOptions(1e-4));  // the learner's
  const torch::Tensor maps = Maps(steps * batch).view({steps, batch, 13, 13});
  const torch::Tensor features = torch::rand({steps, batch, 3});
  for (auto _ : state) {
    const model::PolicyOutput out = net->Sequence(maps, features);
    const torch::Tensor loss = out.logits.logsumexp(-1).mean() + out.values.pow(2).mean();
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  state.SetItemsProcessed(state.iterations() * steps * batch);
  state.counters["GFLOP/s"] = benchmark::Counter(
      6.0 * static_cast<double>(model::MultiplyAddsPerState(config) * steps * batch) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate);
}

// One 3x3 convolution of the encoder's residual layers, [640, C, 13, 13] -> C channels, forward
// only (backward 0), forward and backward with the input's gradient (1) or forward and the
// weights' gradient alone (2, the encoder's first convolution), by LibTorch (kernel 0) or by
// model::Conv3x3's kernel (1).
void Conv(benchmark::State& state) {
  model::UseOneComputeThread();
  const ConvChoice conv(ConvOf(state.range(0)));
  const bool backward = state.range(1) != 0;
  const bool input_grad = state.range(1) == 1;
  const int64_t c = state.range(2);
  torch::manual_seed(1);
  const int64_t n = 640;
  const torch::Tensor x = torch::randn({n, c, 13, 13}).requires_grad_(input_grad);
  const torch::Tensor weight = torch::randn({c, c, 3, 3}).requires_grad_(backward);
  const torch::Tensor bias = torch::randn({c}).requires_grad_(backward);
  const torch::Tensor grad_y = torch::randn({n, c, 13, 13});
  for (auto _ : state) {
    const torch::Tensor y = model::Conv3x3(x, weight, bias);
    if (backward) {
      benchmark::DoNotOptimize(input_grad ? torch::autograd::grad({y}, {x, weight, bias}, {grad_y})
                                          : torch::autograd::grad({y}, {weight, bias}, {grad_y}));
    } else {
      benchmark::DoNotOptimize(y);
    }
  }
  const double multiply_adds = static_cast<double>(n * c * c) * 13 * 13 * 9;
  state.SetItemsProcessed(state.iterations() * n);
  const double passes = 1.0 + (backward ? 1.0 : 0.0) + (input_grad ? 1.0 : 0.0);
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * passes * multiply_adds * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

// One Adam step over the policy network's parameters (16 channels, 256 hidden): LibTorch's
// (fused 0) against model::FusedAdam (1). The cost does not depend on the gradients' values.
void AdamStep(benchmark::State& state) {
  model::UseOneComputeThread();
  model::PolicyNetwork net(GridF(16));
  int64_t floats = 0;
  for (torch::Tensor& p : net->parameters()) {
    p.mutable_grad() = torch::randn_like(p);
    floats += p.numel();
  }
  const torch::optim::AdamOptions options(1e-4);
  std::unique_ptr<torch::optim::Adam> adam =
      state.range(0) != 0 ? std::make_unique<model::FusedAdam>(net->parameters(), options)
                          : std::make_unique<torch::optim::Adam>(net->parameters(), options);
  for (auto _ : state) adam->step();
  state.counters["parameters"] = static_cast<double>(floats);
}

// {batch states, channels, bf16 convolutions, rilo's conv kernel}
BENCHMARK(Inference)
    ->Name("BM_PolicyInference")
    ->ArgNames({"batch", "channels", "bf16", "conv"})
    ->Args({64, 16, 0, 0})
    ->Args({64, 16, 0, 1})
    ->Args({64, 16, 1, 1})
    ->Args({256, 16, 0, 1})
    ->Args({64, 8, 0, 0})
    ->Args({64, 8, 0, 1})
    ->Args({64, 32, 0, 1});
BENCHMARK(TrainStep)
    ->Name("BM_PolicyTrainStep")
    ->ArgNames({"states", "channels", "bf16", "conv"})
    ->Args({640, 16, 0, 0})
    ->Args({640, 16, 0, 1})
    ->Args({640, 16, 1, 1})
    ->Args({640, 8, 0, 0})
    ->Args({640, 8, 0, 1})
    ->Args({640, 32, 0, 0})
    ->Args({640, 32, 0, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(Conv)
    ->Name("BM_Conv3x3")
    ->ArgNames({"kernel", "backward", "channels"})
    ->ArgsProduct({{0, 1}, {0, 1, 2}, {4, 8, 12, 16, 32}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(AdamStep)
    ->Name("BM_AdamStep")
    ->ArgName("fused")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rilo::bench
