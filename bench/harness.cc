// The shared benchmark pieces of harness.h.
#include "bench/harness.h"

#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <latch>
#include <thread>
#include <utility>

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

// Batched inference at `batch` states per forward (no gradient), as the actor runs it.
class InferenceLoop {
 public:
  InferenceLoop(const model::PolicyNetworkConfig& config, int64_t batch)
      : net_(config),
        maps_(Maps(config, batch)),
        features_(torch::rand({batch, config.num_features})),
        states_(batch) {
    net_->eval();
  }
  void operator()() {
    torch::NoGradGuard no_grad;
    model::RecurrentState none;
    benchmark::DoNotOptimize(net_->Step(maps_, features_, &none).logits);
  }
  int64_t states() const { return states_; }

 private:
  model::PolicyNetwork net_;
  torch::Tensor maps_, features_;
  int64_t states_;
};

// One forward + backward + Adam step on `states` states, as the learner runs it.
class TrainLoop {
 public:
  TrainLoop(const model::PolicyNetworkConfig& config, int64_t states)
      : net_(config),
        adam_(net_->parameters(), torch::optim::AdamOptions(1e-4)),  // the learner's
        maps_(Maps(config, states)),
        features_(torch::rand({states, config.num_features})),
        states_(states) {}
  void operator()() {
    model::RecurrentState none;
    const model::PolicyOutput out = net_->Step(maps_, features_, &none);
    const torch::Tensor loss = out.logits.logsumexp(-1).mean() + out.values.pow(2).mean();
    adam_.zero_grad();
    loss.backward();
    adam_.step();
  }
  int64_t states() const { return states_; }

 private:
  model::PolicyNetwork net_;
  model::FusedAdam adam_;
  torch::Tensor maps_, features_;
  int64_t states_;
};

constexpr double kLoopSeconds = 2.0;

}  // namespace

double InferenceStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t batch) {
  InferenceLoop loop(config, batch);
  return static_cast<double>(loop.states()) * CallsPerSecond(kLoopSeconds, [&] { loop(); });
}

double TrainStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t states) {
  TrainLoop loop(config, states);
  return static_cast<double>(loop.states()) * CallsPerSecond(kLoopSeconds, [&] { loop(); });
}

namespace {

// The loops `make_first()` and `make_second()` build, at once, each on a thread of its own:
// each thread builds its loop (its memory in the thread's own malloc arena, as a role's is),
// warms up, waits for the other, then counts its calls until the window ends; the last call
// of each may end after the window, so each rate divides by its thread's own time. Returns
// the two loops' states/s.
template <typename MakeFirst, typename MakeSecond>
std::pair<double, double> RatesTogether(MakeFirst make_first, MakeSecond make_second) {
  std::latch warm(2);
  std::atomic<bool> stop{false};
  const auto timed = [&](auto&& loop) {
    model::UseOneComputeThread();
    loop();
    warm.arrive_and_wait();
    int64_t calls = 0;
    const Clock::time_point start = Clock::now();
    while (!stop.load(std::memory_order_relaxed)) {
      loop();
      ++calls;
    }
    return static_cast<double>(calls * loop.states()) / Seconds(start);
  };
  std::pair<double, double> rates;
  std::thread first([&] { rates.first = timed(make_first()); });
  std::thread second([&] { rates.second = timed(make_second()); });
  warm.wait();
  std::this_thread::sleep_for(std::chrono::duration<double>(kLoopSeconds));
  stop = true;
  first.join();
  second.join();
  return rates;
}

}  // namespace

LoopRates ActAndLearnTogether(const model::PolicyNetworkConfig& config, int64_t batch,
                              int64_t states) {
  const auto [act, learn] = RatesTogether([&] { return InferenceLoop(config, batch); },
                                          [&] { return TrainLoop(config, states); });
  return {act, learn};
}

std::pair<double, double> TwoTrainLoopsTogether(const model::PolicyNetworkConfig& config,
                                                int64_t states) {
  const auto make = [&] { return TrainLoop(config, states); };
  return RatesTogether(make, make);
}

std::pair<double, double> TwoInferenceLoopsTogether(const model::PolicyNetworkConfig& config,
                                                    int64_t batch) {
  const auto make = [&] { return InferenceLoop(config, batch); };
  return RatesTogether(make, make);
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
