// End-to-end against the tight loops, in one run (the machine is noisy, so the figure that
// matters is the ratio): the embedded training pipeline (learner + one actor thread over
// inproc://, grid-f 4-way dense, the default config at the given width) learns from a fixed
// env-step budget; then, in the same process and on the same network, the two tight loops
// that bound it: batched inference at the actor's batch (one state per environment) and a
// training step at the learner's measured mean states per update.
//
// With one intra-op thread per role, acting and learning run side by side on the two cores,
// so the pipeline can go no faster than the slower of the two loops: `ceiling` =
// min(act, learn) states/s and `ratio` = end_to_end / ceiling. `split` is the bound if the
// work could be split perfectly over two cores, 2 / (1/act + 1/learn), and `of_split` =
// end_to_end / split: with learner_threads 2 the update runs on both cores (two shards of the
// batch), so `split` is the bound it is measured against. `split` takes each loop's rate
// alone; BM_LoopsTogether measures them running at once.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "learner/learner.h"
#include "model/compute_threads.h"
#include "model/policy_network.h"
#include "runner/train_config.h"
#include "runner/training_run.h"
#include "tests/testing/random_episodes.h"

namespace rilo::bench {
namespace {

// The default config of a grid-f 4-way learner on the dense reward: every benchmark here.
TrainConfig GridF4WayDense() {
  TrainConfig config = runner::DefaultTrainConfig();
  config.set_env("grid-f");
  config.set_moves("4-way");
  config.set_reward("dense");
  return config;
}

void EndToEnd(benchmark::State& state) {
  const int channels = static_cast<int>(state.range(0));
  const int hidden = static_cast<int>(state.range(1));
  const uint64_t budget = static_cast<uint64_t>(state.range(2));
  const int learner_threads = static_cast<int>(state.range(3));
  const bool bf16 = state.range(4) != 0;
  const int pieces = static_cast<int>(state.range(5));
  if (bf16 && !model::CpuHasBf16Compute()) {  // before NetworkConfigOf, which refuses bf16 here
    state.SkipWithError("this CPU has no bf16 arithmetic");
    return;
  }
  TrainConfig config = GridF4WayDense();
  config.set_channels(channels);
  config.set_hidden(hidden);
  config.set_env_steps(budget);
  config.set_learner_threads(learner_threads);
  config.set_learner_pieces(pieces);
  config.set_precision(bf16 ? "bf16" : "fp32");
  config.set_checkpoint_every(1 << 30);  // only the final checkpoint
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(config);

  for (auto _ : state) {
    const TimedRun run = TrainQuietly(config, "pipeline_bench_run");
    const runner::TrainingSummary& summary = run.summary;
    const double seconds = run.seconds;
    const int64_t states_per_update =
        std::max<int64_t>(1, static_cast<int64_t>(summary.env_steps) / summary.version);
    const double act = InferenceStatesPerSecond(network, config.envs_per_actor());
    const double learn = TrainStatesPerSecond(network, states_per_update);
    const double end_to_end = static_cast<double>(summary.env_steps) / seconds;
    const double ceiling = std::min(act, learn);
    state.counters["end_to_end"] = end_to_end;
    state.counters["act"] = act;
    state.counters["learn"] = learn;
    state.counters["states_per_update"] = static_cast<double>(states_per_update);
    state.counters["ceiling"] = ceiling;
    state.counters["ratio"] = end_to_end / ceiling;
    const double split = 2.0 / (1.0 / act + 1.0 / learn);
    state.counters["split"] = split;
    state.counters["of_split"] = end_to_end / split;
    state.counters["learn_GFLOP/s"] =
        6.0 * static_cast<double>(model::MultiplyAddsPerState(network)) * learn * 1e-9;
  }
}

// {channels, hidden, env-step budget, learner threads, bf16 convolutions, pieces of each
// update's batch (0: one per learner thread)}
BENCHMARK(EndToEnd)
    ->Name("BM_EndToEnd")
    ->ArgNames({"channels", "hidden", "steps", "learner_threads", "bf16", "pieces"})
    ->Args({8, 128, 200000, 1, 0, 0})
    ->Args({16, 256, 200000, 1, 0, 0})
    ->Args({16, 256, 200000, 2, 0, 0})
    ->Args({16, 256, 200000, 2, 0, 3})
    ->Args({16, 256, 200000, 2, 0, 4})
    ->Args({16, 256, 200000, 2, 1, 0})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// BM_LoopsTogether/channels/hidden/states: the two tight loops of BM_EndToEnd without the
// run (the actor's batch of the default config, `states` per training step), alone and then
// at once, one on each core: `split_together` is the bound when both cores are busy all the
// time, each loop slowed by what the other does to the shared caches and memory. 200 states
// is a two-shard update's shard. Not 400: the together loops run on threads, and a thread's
// glibc arena maps a block above 64 MiB afresh each time (common/allocator.cc), so the
// 400-state loop there page-faulted 8.4k times a step and ran 3.1k states/s, less than half
// its rate on the main thread; rilo's own update does not (a two-thread `rilo train` on
// grid-f faulted about 230 pages an update). `learn_pair` and `act_pair` run two training
// loops and two inference loops (half the actor's batch each) at once, and `alternating`
// bounds a pipeline that runs the two in turn on both cores rather than side by side.
void LoopsTogether(benchmark::State& state) {
  TrainConfig config = GridF4WayDense();
  config.set_channels(static_cast<int>(state.range(0)));
  config.set_hidden(static_cast<int>(state.range(1)));
  const int64_t states = state.range(2);
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(config);
  model::UseOneComputeThread();
  for (auto _ : state) {
    const double act = InferenceStatesPerSecond(network, config.envs_per_actor());
    const double learn = TrainStatesPerSecond(network, states);
    const LoopRates together = ActAndLearnTogether(network, config.envs_per_actor(), states);
    state.counters["act"] = act;
    state.counters["learn"] = learn;
    state.counters["act_together"] = together.act;
    state.counters["learn_together"] = together.learn;
    state.counters["split"] = 2.0 / (1.0 / act + 1.0 / learn);
    state.counters["split_together"] = 2.0 / (1.0 / together.act + 1.0 / together.learn);
    // Two training loops at once, as an update's two shards: each one's rate.
    const auto [one, other] = TwoTrainLoopsTogether(network, states);
    state.counters["learn_pair"] = (one + other) / 2.0;
    // A design that alternates instead of overlapping: both cores infer (the actor's batch
    // split between them), then both train. Its bound: the two phases' times per state added.
    const auto [act_one, act_other] =
        TwoInferenceLoopsTogether(network, std::max(1, config.envs_per_actor() / 2));
    state.counters["act_pair"] = (act_one + act_other) / 2.0;
    state.counters["alternating"] = 1.0 / (1.0 / (act_one + act_other) + 1.0 / (one + other));
  }
}

BENCHMARK(LoopsTogether)
    ->Name("BM_LoopsTogether")
    ->ArgNames({"channels", "hidden", "states"})
    ->Args({16, 256, 200})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// BM_LearnerUpdate/threads/pieces: the learner's whole update (Learner::Update: observations,
// V-trace, the loss, backward on `pieces` pieces (0: one per thread) taken by `threads`
// threads, gradient clipping, Adam) on one batch of 64 random grid-f 13x13 4-way episodes,
// the default config, against the tight training loop on the same number of states in the
// same run: `update` and `tight` states/s, and
// `overhead` = tight / update - 1, the update's time beyond the bare forward, backward and
// Adam step (with threads 2, `tight` is still one thread's: compare it with threads 1).
void LearnerUpdate(benchmark::State& state) {
  model::UseOneComputeThread();
  const TrainConfig c = GridF4WayDense();
  const env::EnvConfig env = runner::EnvConfigOf(c);
  learner::LearnerConfig learner_config = runner::LearnerConfigOf(c);
  learner_config.compute_threads = static_cast<int>(state.range(0));
  learner_config.update_pieces = static_cast<int>(state.range(1));
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(c);
  learner::Learner learner(env, network, learner_config, 1);
  testing::RandomEpisodeOptions options;
  options.behaviour_log_probs = true;
  options.tau = false;
  std::vector<TrajectoryMessage> batch =
      testing::RandomEpisodes(env, c.batch_episodes(), 3, options);
  int64_t states = 0;
  for (const TrajectoryMessage& m : batch) states += m.trajectory().actions_size();
  for (auto _ : state) {
    const double update = static_cast<double>(states) * CallsPerSecond(2.0, [&] {
                            // Restamped each time: the learner drops episodes of a policy too many
                            // versions old.
                            for (TrajectoryMessage& m : batch) {
                              m.mutable_trajectory()->set_policy_version(learner.version());
                            }
                            benchmark::DoNotOptimize(learner.Update(batch));
                          });
    const double tight = TrainStatesPerSecond(network, states);
    state.counters["states"] = static_cast<double>(states);
    state.counters["update"] = update;
    state.counters["tight"] = tight;
    state.counters["overhead"] = tight / update - 1.0;
  }
}

BENCHMARK(LearnerUpdate)
    ->Name("BM_LearnerUpdate")
    ->ArgNames({"threads", "pieces"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 3})
    ->Args({2, 4})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace rilo::bench
