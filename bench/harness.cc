// The shared benchmark pieces of harness.h.
#include "bench/harness.h"

#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "common/allocator.h"
#include "model/compute_threads.h"
#include "model/fused_adam.h"
#include "tests/testing/temp_path.h"

namespace rilo::bench {
namespace {

// The malloc settings the rilo binary starts with (common/allocator.h), so that benchmarks
// time what rilo runs; set before main, while no thread exists. RILO_BENCH_DEFAULT_MALLOC=1
// leaves glibc's defaults, for the comparison.
const bool kMallocKept =
    std::getenv("RILO_BENCH_DEFAULT_MALLOC") == nullptr && KeepFreedMemoryForReuse();

// Random maps in the paper's cell codes (the network makes its input planes from them).
torch::Tensor Maps(const model::PolicyNetworkConfig& config, int64_t n) {
  return torch::randint(-1, 4, {n, config.height, config.width}).to(torch::kFloat32);
}

}  // namespace

double InferenceStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t batch) {
  model::PolicyNetwork net(config);
  net->eval();
  const torch::Tensor maps = Maps(config, batch);
  const torch::Tensor features = torch::rand({batch, config.num_features});
  torch::NoGradGuard no_grad;
  model::RecurrentState none;
  return static_cast<double>(batch) * CallsPerSecond(2.0, [&] {
           benchmark::DoNotOptimize(net->Step(maps, features, &none).logits);
         });
}

double TrainStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t states) {
  model::PolicyNetwork net(config);
  model::FusedAdam adam(net->parameters(), torch::optim::AdamOptions(1e-4));  // the learner's
  const torch::Tensor maps = Maps(config, states);
  const torch::Tensor features = torch::rand({states, config.num_features});
  model::RecurrentState none;
  return static_cast<double>(states) * CallsPerSecond(2.0, [&] {
           const model::PolicyOutput out = net->Step(maps, features, &none);
           const torch::Tensor loss = out.logits.logsumexp(-1).mean() + out.values.pow(2).mean();
           adam.zero_grad();
           loss.backward();
           adam.step();
         });
}

TimedRun TrainQuietly(const TrainConfig& config, const std::string& folder_name) {
  const std::string dir = testing::TempPath(folder_name);
  runner::TrainingRunOptions options;
  options.out = dir;
  options.progress = false;
  std::FILE* sink = std::fopen("/dev/null", "w");
  options.log = sink;
  const std::atomic<bool> stop{false};
  TimedRun run;
  const Clock::time_point start = Clock::now();
  run.summary = runner::RunTraining(config, options, stop);
  run.seconds = Seconds(start);
  std::fclose(sink);
  std::filesystem::remove_all(dir);
  model::UseOneComputeThread();
  return run;
}

}  // namespace rilo::bench
