// The discriminator role against the learner it feeds, in one run (ratios, not absolute
// figures, are what matter on this noisy machine).
//
// BM_Discriminator/method/channels/train_episodes: Discriminator::ScoreAndTrain on batches of
// 16 tau = 1 learner trajectories (grid-f 13x13, knight planner episodes: the paper's
// disjoint-action learner) against 4-way planner demos, D's encoder at the given width,
// training on that many of the 16 per step (0: all). `trajectories` =
// scored trajectories/s; `states` = learner states/s; `learner` = the policy learner's
// tight-loop train step on the same states per update (64 such episodes); `ratio` = states /
// learner: above 1, D keeps up with the learner when each has a core.
//
// BM_DiscriminatorRoles: the same work split between a trainer and scorers (below).
//
// BM_EndToEndImitation: the embedded three-role pipeline (actor, discriminator, learner over
// inproc://, grid-f 4-way learner imitating 4-way planner demos with ATD) against the bound the
// three tight loops set on two cores: the actor is one thread, so the pipeline can go no
// faster than its loop, nor than two cores doing all three roles' work (`split`, from the
// one-thread loops); ceiling = min(act, split), and also <= learn or disc when that role
// has one thread; ratio = end_to_end / ceiling.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/harness.h"
#include "discriminator_service/discriminator.h"
#include "expert/demo_recorder.h"
#include "model/compute_threads.h"
#include "runner/train_config.h"
#include "runner/training_run.h"
#include "tests/testing/temp_path.h"

namespace rilo::bench {
namespace {

constexpr int kDiscBatch = 16;

env::GridConfig GridF(env::MoveStyle moves) {
  env::GridConfig c;
  c.kind = env::GridKind::kFull;
  c.moves = moves;
  return env::ValidateGridConfig(c);
}

// Planner episodes of `env`, as a demo log would hold them.
std::vector<Trajectory> PlannerEpisodes(const env::GridConfig& env, int episodes, uint64_t seed) {
  expert::DemoRecording recording;
  recording.env = env;
  recording.episodes = static_cast<uint64_t>(episodes);
  recording.seed = seed;
  recording.out = testing::TempPath("discriminator_bench_demos");
  recording.overwrite = true;
  expert::RecordPlannerDemos(recording);
  std::vector<Trajectory> out = discriminator::LoadExpertDemos(recording.out, env);
  std::filesystem::remove(recording.out);
  return out;
}

// Learner messages (tau = 1) from `episodes`, cut to at most `max_states` states each.
std::vector<TrajectoryMessage> LearnerBatch(const std::vector<Trajectory>& episodes, size_t from,
                                            int max_states) {
  std::vector<TrajectoryMessage> batch;
  for (int i = 0; i < kDiscBatch; ++i) {
    TrajectoryMessage m;
    Trajectory* t = m.mutable_trajectory();
    *t = episodes[(from + static_cast<size_t>(i)) % episodes.size()];
    if (max_states > 0 && t->positions_size() > max_states) {
      t->mutable_positions()->Truncate(max_states);
    }
    t->set_tau(true);
    batch.push_back(m);
  }
  return batch;
}

int64_t StatesIn(const std::vector<TrajectoryMessage>& batch) {
  int64_t n = 0;
  for (const TrajectoryMessage& m : batch) n += m.trajectory().positions_size();
  return n;
}

using DiscriminatorOp =
    discriminator::ScoreMetrics (discriminator::Discriminator::*)(std::vector<TrajectoryMessage>*);

// Learner states/s of D's ScoreAndTrain (or `op`) on batches drawn from `learner_episodes`.
double DiscriminatorStatesPerSecond(
    const env::GridConfig& env, const discriminator::DiscriminatorConfig& config,
    std::vector<Trajectory> demos, const std::vector<Trajectory>& learner_episodes, int max_states,
    double* trajectories_per_second,
    DiscriminatorOp op = &discriminator::Discriminator::ScoreAndTrain) {
  discriminator::Discriminator d(env, config, std::move(demos));
  size_t from = 0;
  int64_t states = 0, trajectories = 0;
  const double calls = CallsPerSecond(2.0, [&] {
    std::vector<TrajectoryMessage> batch = LearnerBatch(learner_episodes, from, max_states);
    from += kDiscBatch;
    states += StatesIn(batch);
    trajectories += kDiscBatch;
    benchmark::DoNotOptimize((d.*op)(&batch));
  });
  // CallsPerSecond ran the body once more (warm-up) than it timed; the per-call means cover it.
  const double calls_made = static_cast<double>(trajectories) / kDiscBatch;
  *trajectories_per_second = calls * kDiscBatch;
  return calls * static_cast<double>(states) / calls_made;
}

discriminator::ImitationMethod MethodOf(int64_t index) {
  switch (index) {
    case 0:
      return discriminator::ImitationMethod::kCsd;
    case 1:
      return discriminator::ImitationMethod::kSsd;
    case 2:
      return discriminator::ImitationMethod::kRtgd;
    default:
      return discriminator::ImitationMethod::kAtd;
  }
}

// The discriminator benchmarks' case: a grid-f 13x13 knight learner's planner episodes
// against 4-way planner demos (the paper's disjoint-action pair), with its train config and
// D's config from it, on one thread (against the learner's one-thread loop).
struct KnightCase {
  env::GridConfig learner_env;
  std::vector<Trajectory> demos, learner;
  TrainConfig train;
  discriminator::DiscriminatorConfig config;
};

KnightCase KnightAgainstFourWay() {
  KnightCase c;
  c.learner_env = GridF(env::MoveStyle::kKnight);
  c.demos = PlannerEpisodes(GridF(env::MoveStyle::kFourWay), 2000, 1);
  c.learner = PlannerEpisodes(c.learner_env, 2000, 2);
  c.train = runner::DefaultTrainConfig();
  c.train.set_env("grid-f");
  c.train.set_moves("knight");
  c.config = runner::DiscriminatorConfigOf(c.train);
  c.config.compute_threads = 1;
  return c;
}

void DiscriminatorThroughput(benchmark::State& state) {
  model::UseOneComputeThread();
  KnightCase c = KnightAgainstFourWay();
  c.config.method = MethodOf(state.range(0));
  c.config.channels = static_cast<int>(state.range(1));
  c.config.train_episodes = static_cast<int>(state.range(2));
  const ConvChoice conv(state.range(3) != 0 ? model::Conv3x3Kernel::kKernel
                                            : model::Conv3x3Kernel::kLibTorch);
  for (auto _ : state) {
    double trajectories = 0;
    const double states =
        DiscriminatorStatesPerSecond(c.learner_env, c.config, c.demos, c.learner, 0, &trajectories);
    int64_t learner_states = 0;
    for (const Trajectory& t : c.learner) learner_states += t.positions_size();
    const auto per_update = static_cast<int64_t>(64.0 * static_cast<double>(learner_states) /
                                                 static_cast<double>(c.learner.size()));
    const double learn = TrainStatesPerSecond(runner::NetworkConfigOf(c.train), per_update);
    state.counters["trajectories"] = trajectories;
    state.counters["states"] = states;
    state.counters["learner"] = learn;
    state.counters["ratio"] = states / learn;
  }
}

BENCHMARK(DiscriminatorThroughput)
    ->Name("BM_Discriminator")
    ->ArgNames({"csd_ssd_rtgd_atd", "channels", "train_episodes", "conv"})
    ->ArgsProduct({{0, 1, 2, 3}, {8, 16}, {0, 4}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// BM_DiscriminatorRoles/train_episodes: D's work split as scorers split it (ATD, 16
// channels, one thread each, the batches of BM_Discriminator). `together` = learner states/s
// of ScoreAndTrain (one discriminator that scores and trains); `trainer` = of Train alone
// (the discriminator with scorers: the step on train_episodes of every 16); `scorer` = of
// Score alone (one scorer). With a core for the trainer and one for each of k scorers, D's
// part of the pipeline runs at min(trainer, k * scorer) states/s: `with_1`, `with_2`, `with_4`.
void DiscriminatorRoles(benchmark::State& state) {
  model::UseOneComputeThread();
  KnightCase c = KnightAgainstFourWay();
  c.config.method = discriminator::ImitationMethod::kAtd;
  c.config.channels = 16;
  c.config.train_episodes = static_cast<int>(state.range(0));
  for (auto _ : state) {
    double trajectories = 0;
    const auto rate = [&](DiscriminatorOp op) {
      return DiscriminatorStatesPerSecond(c.learner_env, c.config, c.demos, c.learner, 0,
                                          &trajectories, op);
    };
    const double together = rate(&discriminator::Discriminator::ScoreAndTrain);
    const double trainer = rate(&discriminator::Discriminator::Train);
    const double scorer = rate(&discriminator::Discriminator::Score);
    state.counters["together"] = together;
    state.counters["trainer"] = trainer;
    state.counters["scorer"] = scorer;
    for (int k : {1, 2, 4}) {
      state.counters["with_" + std::to_string(k)] = std::min(trainer, k * scorer);
    }
  }
}

BENCHMARK(DiscriminatorRoles)
    ->Name("BM_DiscriminatorRoles")
    ->ArgNames({"train_episodes"})
    ->Arg(0)
    ->Arg(4)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void EndToEndImitation(benchmark::State& state) {
  const auto budget = static_cast<uint64_t>(state.range(0));
  const int learner_threads = static_cast<int>(state.range(1));
  const int disc_channels = static_cast<int>(state.range(2));
  const int disc_train = static_cast<int>(state.range(3));
  const bool bf16 = state.range(4) != 0;
  const int disc_threads = static_cast<int>(state.range(5));
  const ConvChoice conv(state.range(6) != 0 ? model::Conv3x3Kernel::kDefault
                                            : model::Conv3x3Kernel::kLibTorch);
  const int disc_every = static_cast<int>(state.range(7));
  if (bf16 && !model::CpuHasBf16Compute()) {  // before NetworkConfigOf, which refuses bf16 here
    state.SkipWithError("this CPU has no bf16 arithmetic");
    return;
  }
  const env::GridConfig env = GridF(env::MoveStyle::kFourWay);
  const std::string demo_log = testing::TempPath("discriminator_bench_e2e_demos");
  {
    expert::DemoRecording recording;
    recording.env = env;
    recording.episodes = 2000;
    recording.seed = 1;
    recording.out = demo_log;
    recording.overwrite = true;
    expert::RecordPlannerDemos(recording);
  }
  TrainConfig config = runner::DefaultTrainConfig();
  config.set_env("grid-f");
  config.set_moves("4-way");
  config.set_demos(demo_log);
  config.set_imitation_method("atd");
  config.set_env_steps(budget);
  config.set_checkpoint_every(1 << 30);
  config.set_learner_threads(learner_threads);
  config.set_discriminator_channels(disc_channels);
  config.set_discriminator_train_episodes(disc_train);
  config.set_discriminator_train_every(disc_every);
  config.set_discriminator_threads(disc_threads);
  config.set_precision(bf16 ? "bf16" : "fp32");
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(config);

  for (auto _ : state) {
    const TimedRun run = TrainQuietly(config, "discriminator_bench_run");
    const runner::TrainingSummary& summary = run.summary;
    const double seconds = run.seconds;
    const uint64_t episodes = std::max<uint64_t>(1, summary.scored + summary.passed);
    const int mean_states = std::max(
        2, static_cast<int>(static_cast<double>(summary.env_steps) / static_cast<double>(episodes) +
                            0.5));
    const int64_t states_per_update =
        std::max<int64_t>(1, static_cast<int64_t>(summary.env_steps) / summary.version);
    const double act = InferenceStatesPerSecond(network, config.envs_per_actor());
    const double learn = TrainStatesPerSecond(network, states_per_update);
    // D on learner-like episodes: 4-way planner episodes cut to the run's mean length.
    double trajectories = 0;
    const std::vector<Trajectory> demos = discriminator::LoadExpertDemos(demo_log, env);
    discriminator::DiscriminatorConfig disc_config = runner::DiscriminatorConfigOf(config);
    disc_config.compute_threads = 1;  // the one-thread loop: what a core does
    const double disc =
        DiscriminatorStatesPerSecond(env, disc_config, demos, demos, mean_states, &trajectories);
    const double end_to_end = static_cast<double>(summary.env_steps) / seconds;
    // A role of two threads or more is not bound by one core: only the even split is.
    const double split = 2.0 / (1.0 / act + 1.0 / learn + 1.0 / disc);
    double ceiling = std::min(act, split);
    if (learner_threads == 1) ceiling = std::min(ceiling, learn);
    if (disc_threads == 1) ceiling = std::min(ceiling, disc);
    state.counters["end_to_end"] = end_to_end;
    state.counters["act"] = act;
    state.counters["learn"] = learn;
    state.counters["disc"] = disc;
    state.counters["mean_episode"] =
        static_cast<double>(summary.env_steps) / static_cast<double>(episodes);
    state.counters["ceiling"] = ceiling;
    state.counters["ratio"] = end_to_end / ceiling;
    state.counters["split"] = split;
  }
  std::filesystem::remove(demo_log);
}

// {env-step budget, learner threads, discriminator channels, episodes D trains on per step
// (0: all), bf16 convolutions, discriminator threads, convolutions (0: LibTorch's everywhere,
// 1: rilo's default, model/conv3x3.h), D steps on one batch of every disc_every (1: all)}
BENCHMARK(EndToEndImitation)
    ->Name("BM_EndToEndImitation")
    ->ArgNames({"steps", "learner_threads", "disc_channels", "disc_train", "bf16", "disc_threads",
                "conv", "disc_every"})
    ->Args({100000, 1, 8, 0, 0, 1, 1, 1})
    ->Args({100000, 2, 8, 0, 0, 1, 1, 1})
    ->Args({100000, 2, 8, 0, 0, 2, 0, 1})
    ->Args({100000, 2, 8, 0, 0, 2, 1, 1})
    ->Args({100000, 2, 16, 0, 0, 1, 1, 1})
    ->Args({100000, 2, 16, 0, 0, 2, 1, 1})
    ->Args({100000, 1, 16, 0, 0, 2, 1, 1})
    ->Args({100000, 2, 16, 0, 1, 2, 1, 1})
    ->Args({100000, 2, 16, 8, 0, 2, 1, 1})
    ->Args({100000, 2, 16, 4, 0, 2, 1, 1})
    ->Args({100000, 2, 16, 2, 0, 2, 1, 1})
    ->Args({100000, 2, 16, 2, 1, 2, 1, 1})
    ->Args({100000, 2, 16, 0, 0, 2, 1, 2})
    ->Args({100000, 2, 16, 0, 0, 2, 1, 4})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace rilo::bench
