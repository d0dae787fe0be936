// rilo_op_profile: where one training step of the policy network spends its time, per LibTorch
// op (forward, backward and Adam, one intra-op thread, as the learner runs it). Self time is an
// op's time less the ops it called, so the rows add up to the step.
//
//   rilo_op_profile [--env grid-f|doom-myway] [--states N] [--channels C] [--hidden H]
//                   [--precision fp32|bf16] [--steps K]
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "model/compute_threads.h"
#include "model/fused_adam.h"
#include "model/policy_network.h"
#include "runner/train_config.h"

namespace {

namespace profiler = torch::autograd::profiler;

struct Options {
  std::string env = "grid-f";
  int64_t states = 640;
  int channels = 0;  // 0: the env's default (16 grid-f, 32 doom-myway)
  int hidden = 256;
  std::string precision = "fp32";
  int steps = 10;
};

constexpr const char* kUsage =
    "usage: rilo_op_profile [--env grid-f|doom-myway] [--states N] [--channels C] [--hidden H]\n"
    "                       [--precision fp32|bf16] [--steps K]\n"
    "Times K training steps (default 10, after 2 warm-up steps), profiles K more of the policy\n"
    "network of --env (grid-f's, or doom-myway's pixel encoder and LSTM with its defaults;\n"
    "--channels and --hidden then as given) on N random states (default 640) and prints each\n"
    "op's self time per step.\n";

bool ParsePositive(std::string_view text, int64_t max, int64_t* out) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < 1 || v > max) return false;
  *out = v;
  return true;
}

// Returns 0 to run, or the exit status.
int Parse(int argc, char** argv, Options* options) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      return -1;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "rilo_op_profile: %s needs a value\n%s", argv[i], kUsage);
      return 2;
    }
    const std::string_view value = argv[++i];
    int64_t n = 0;
    bool ok = true;
    if (flag == "--env") {
      options->env = std::string(value);
      ok = value == "grid-f" || value == "doom-myway";
    } else if (flag == "--states") {
      ok = ParsePositive(value, 1 << 16, &options->states);
    } else if (flag == "--channels") {
      ok = ParsePositive(value, 256, &n);
      options->channels = static_cast<int>(n);
    } else if (flag == "--hidden") {
      ok = ParsePositive(value, 4096, &n);
      options->hidden = static_cast<int>(n);
    } else if (flag == "--steps") {
      ok = ParsePositive(value, 10000, &n);
      options->steps = static_cast<int>(n);
    } else if (flag == "--precision") {
      options->precision = std::string(value);
      ok = value == "fp32" || value == "bf16";
    } else {
      std::fprintf(stderr, "rilo_op_profile: unknown flag %s\n%s", argv[i - 1], kUsage);
      return 2;
    }
    if (!ok) {
      std::fprintf(
          stderr,
          "rilo_op_profile: bad value '%s' for %s (states 1-65536, channels 1-256, "
          "hidden 1-4096, steps 1-10000, precision fp32 or bf16, env grid-f or doom-myway)\n",
          argv[i], argv[i - 1]);
      return 2;
    }
  }
  return 0;
}

struct OpTime {
  double self_us = 0;
  int64_t calls = 0;
};

// Self time per op name from the profiler's push / pop pairs, nested per thread.
std::map<std::string, OpTime> SelfTimes(const profiler::thread_event_lists& threads) {
  std::map<std::string, OpTime> by_name;
  struct Open {
    const profiler::LegacyEvent* push;
    double children_us;
  };
  for (const std::vector<profiler::LegacyEvent>& events : threads) {
    std::vector<Open> stack;
    for (const profiler::LegacyEvent& e : events) {
      if (e.kind() == profiler::EventKind::PushRange) {
        stack.push_back({&e, 0.0});
      } else if (e.kind() == profiler::EventKind::PopRange && !stack.empty()) {
        const Open open = stack.back();
        stack.pop_back();
        const double inclusive = open.push->cpuElapsedUs(e);
        OpTime& t = by_name[open.push->name()];
        t.self_us += inclusive - open.children_us;
        ++t.calls;
        if (!stack.empty()) stack.back().children_us += inclusive;
      }
    }
  }
  return by_name;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const int status = Parse(argc, argv, &options); status != 0) return status < 0 ? 0 : status;
  rilo::model::UseOneComputeThread();
  rilo::TrainConfig train = rilo::runner::DefaultTrainConfig();
  const bool doom = options.env == "doom-myway";
  if (doom) rilo::runner::SetDoomDefaults(&train);
  if (options.channels > 0) train.set_channels(options.channels);
  train.set_hidden(options.hidden);
  train.set_precision(options.precision);
  if (options.precision == "bf16" && !rilo::model::CpuHasBf16Compute()) {
    std::fprintf(stderr, "rilo_op_profile: this CPU has no bf16 arithmetic; use fp32\n");
    return 2;
  }
  const rilo::model::PolicyNetworkConfig config = rilo::runner::NetworkConfigOf(train);
  rilo::model::PolicyNetwork net(config);
  rilo::model::FusedAdam adam(net->parameters(), torch::optim::AdamOptions(1e-4));
  const torch::Tensor maps =
      doom ? torch::rand(rilo::model::MapShape(config, options.states))
           : torch::randint(-1, 4, {options.states, config.height, config.width})
                 .to(torch::kFloat32);
  const torch::Tensor features = torch::rand({options.states, config.num_features});
  auto step = [&] {
    // One LSTM step from a zero state for doom-myway: the encoder's share of an unroll.
    rilo::model::RecurrentState state = net->InitialState(options.states);
    const rilo::model::PolicyOutput out = net->Step(maps, features, &state);
    const torch::Tensor loss = out.logits.logsumexp(-1).mean() + out.values.pow(2).mean();
    adam.zero_grad();
    loss.backward();
    adam.step();
  };
  step();
  step();
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < options.steps; ++i) step();
  const double plain_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      options.steps;
  start = std::chrono::steady_clock::now();
  profiler::enableProfilerLegacy(
      torch::profiler::impl::ProfilerConfig(torch::profiler::impl::ProfilerState::CPU));
  for (int i = 0; i < options.steps; ++i) step();
  const profiler::thread_event_lists events = profiler::disableProfilerLegacy();
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() /
      options.steps;

  const std::map<std::string, OpTime> by_name = SelfTimes(events);
  std::vector<std::pair<std::string, OpTime>> rows(by_name.begin(), by_name.end());
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return a.second.self_us > b.second.self_us; });
  double total_us = 0;
  for (const auto& [name, t] : rows) total_us += t.self_us;
  std::printf("%lld states, %d channels, hidden %d, %s: %.1f ms per step, %.1f ms profiled\n",
              static_cast<long long>(options.states), train.channels(), options.hidden,
              options.precision.c_str(), plain_ms, wall_ms);
  std::printf("%-44s %8s %10s %7s\n", "op", "calls", "self ms", "share");
  double shown = 0;
  for (const auto& [name, t] : rows) {
    if (shown > 0.98 * total_us) break;
    shown += t.self_us;
    std::printf("%-44s %8lld %10.2f %6.1f%%\n", name.c_str(),
                static_cast<long long>(t.calls / options.steps), t.self_us / 1e3 / options.steps,
                100.0 * t.self_us / total_us);
  }
  std::printf("%-44s %8s %10.2f\n", "(all ops)", "", total_us / 1e3 / options.steps);
  return 0;
}
