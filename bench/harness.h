// What the pipeline benchmarks share: the tight loops the embedded roles are measured against
// (batched inference, one training step), a timer that runs a body repeatedly, and a quiet
// timed training run. Thread safety: each call builds its own network; run them from one
// thread.
#ifndef RILO_BENCH_HARNESS_H_
#define RILO_BENCH_HARNESS_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>

#include "model/conv3x3.h"
#include "model/policy_network.h"
#include "rilo/train_config.pb.h"
#include "runner/training_run.h"

namespace rilo::bench {

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Runs `body` once to warm up, then repeatedly for at least `min_seconds`; returns timed calls
// per second.
template <typename Body>
double CallsPerSecond(double min_seconds, Body body) {
  body();  // warm-up: first-call allocations and lazy initialisation
  int64_t calls = 0;
  const Clock::time_point start = Clock::now();
  while (Seconds(start) < min_seconds) {
    body();
    ++calls;
  }
  return static_cast<double>(calls) / Seconds(start);
}

// Selects the encoder's convolution for one benchmark (model::SetConv3x3Kernel) and restores
// rilo's default after it.
class ConvChoice {
 public:
  explicit ConvChoice(model::Conv3x3Kernel kernel) { model::SetConv3x3Kernel(kernel); }
  ~ConvChoice() { model::SetConv3x3Kernel(model::Conv3x3Kernel::kDefault); }
  ConvChoice(const ConvChoice&) = delete;
  ConvChoice& operator=(const ConvChoice&) = delete;
};

// States/s of batched inference at `batch` states per forward (no gradient).
double InferenceStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t batch);

// States/s of one forward + backward + Adam step on `states` states.
double TrainStatesPerSecond(const model::PolicyNetworkConfig& config, int64_t states);

// The actor's and the learner's tight loops (as above) at once, each on a thread of its own,
// both timed over the same window after their warm-ups: what each runs at while the other
// core is busy too, as in the pipeline. The loops above time one alone on a quiet machine.
struct LoopRates {
  double act = 0;    // inference states/s
  double learn = 0;  // training states/s
};
LoopRates ActAndLearnTogether(const model::PolicyNetworkConfig& config, int64_t batch,
                              int64_t states);
// Two of the learner's loops at once, one on each core (as the two shards of an update run):
// each one's states/s.
std::pair<double, double> TwoTrainLoopsTogether(const model::PolicyNetworkConfig& config,
                                                int64_t states);
// Two inference loops at once, one on each core, `batch` states per forward each (the actor's
// batch split between two threads): each one's states/s.
std::pair<double, double> TwoInferenceLoopsTogether(const model::PolicyNetworkConfig& config,
                                                    int64_t batch);

struct TimedRun {
  runner::TrainingSummary summary;
  double seconds = 0;
};

// Trains `config` to its budget in a temporary run folder (removed afterwards), logging
// nothing; then sets one compute thread again for the tight loops that follow.
TimedRun TrainQuietly(const TrainConfig& config, const std::string& folder_name);

}  // namespace rilo::bench

#endif  // RILO_BENCH_HARNESS_H_
