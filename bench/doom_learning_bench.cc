// doom-myway's learning roles on batches of its episodes, one intra-op thread, with the
// defaults `rilo train --env doom-myway` takes (runner::SetDoomDefaults: 42x42 RGB frames,
// Pathak et al.'s policy, the paper's ViZDoom D, 16 episodes a batch): where an update's time
// goes. items_per_second counts states (one per action). Episodes are random walks from the
// sparse spawn, arg `length` actions long (525: the 2100-tic timeout).
//   BM_DoomObservations: the codec drawing every state's frames again (the learner's share).
//   BM_DoomLearnerUpdate: Learner::Update (observations, the LSTM unroll, backward, Adam);
//     arg `unroll` its windows (learner/learner.h unroll_length, 0: whole episodes).
//   BM_DoomDiscriminatorStep: Discriminator::ScoreAndTrain on the same batch (ATD, 8 pairs).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "actor/actor.h"
#include "common/rng.h"
#include "discriminator_service/discriminator.h"
#include "env/doom/doom_world.h"
#include "env/registry/env_config.h"
#include "learner/learner.h"
#include "model/compute_threads.h"
#include "runner/train_config.h"
#include "tests/testing/random_episodes.h"
#include "trajectory_log/state_record.h"

namespace rilo::bench {
namespace {

TrainConfig DoomConfig() {
  TrainConfig c = runner::DefaultTrainConfig();
  runner::SetDoomDefaults(&c);
  c.set_demos("unused");  // imitating: the sparse reward
  return c;
}

std::vector<TrajectoryMessage> RandomWalks(const env::EnvConfig& config, int episodes, int length,
                                           uint64_t seed) {
  testing::RandomEpisodeOptions options;
  options.max_length = length;
  options.behaviour_log_probs = true;
  return testing::RandomEpisodes(config, episodes, seed, options);
}

int64_t States(const std::vector<TrajectoryMessage>& batch) {
  int64_t n = 0;
  for (const TrajectoryMessage& m : batch) n += m.trajectory().actions_size();
  return n;
}

void BM_DoomObservations(benchmark::State& state) {
  const TrainConfig c = DoomConfig();
  const env::EnvConfig config = runner::EnvConfigOf(c);
  const std::vector<TrajectoryMessage> batch =
      RandomWalks(config, c.batch_episodes(), static_cast<int>(state.range(0)), 3);
  const std::unique_ptr<env::ObservationCodec> codec = env::MakeObservationCodec(config);
  std::vector<float> map(codec->spec().map_floats());
  std::vector<float> features(static_cast<size_t>(codec->num_features()));
  for (auto _ : state) {
    for (const TrajectoryMessage& m : batch) {
      const int n = codec->Begin(trajlog::StateRecordOf(m.trajectory()));
      for (int s = 0; s < n; ++s) codec->WriteWithTau(s, true, map.data(), features.data());
    }
    benchmark::DoNotOptimize(map.data());
  }
  state.SetItemsProcessed(state.iterations() * States(batch));
}
BENCHMARK(BM_DoomObservations)->ArgName("length")->Arg(100)->Unit(benchmark::kMillisecond);

void BM_DoomLearnerUpdate(benchmark::State& state) {
  model::UseOneComputeThread();
  const TrainConfig c = DoomConfig();
  const env::EnvConfig config = runner::EnvConfigOf(c);
  learner::LearnerConfig learner_config = runner::LearnerConfigOf(c);
  learner_config.compute_threads = static_cast<int>(state.range(1));
  learner_config.unroll_length = static_cast<int>(state.range(2));
  learner::Learner learner(config, runner::NetworkConfigOf(c), learner_config, 1);
  std::vector<TrajectoryMessage> batch =
      RandomWalks(config, c.batch_episodes(), static_cast<int>(state.range(0)), 3);
  for (auto _ : state) {
    // Restamped each time: the learner drops episodes of a policy too many versions old.
    for (TrajectoryMessage& m : batch)
      m.mutable_trajectory()->set_policy_version(learner.version());
    benchmark::DoNotOptimize(learner.Update(batch));
  }
  state.SetItemsProcessed(state.iterations() * States(batch));
}
BENCHMARK(BM_DoomLearnerUpdate)
    ->ArgNames({"length", "threads", "unroll"})
    ->Args({100, 1, 0})
    ->Args({100, 2, 0})
    ->Args({525, 1, 0})
    ->Args({525, 1, 20})
    ->Args({525, 2, 20})
    ->Unit(benchmark::kMillisecond);

void BM_DoomDiscriminatorStep(benchmark::State& state) {
  model::UseOneComputeThread();
  const TrainConfig c = DoomConfig();
  const env::EnvConfig config = runner::EnvConfigOf(c);
  discriminator::DiscriminatorConfig d = runner::DiscriminatorConfigOf(c);
  d.compute_threads = static_cast<int>(state.range(1));
  std::vector<Trajectory> demos;
  for (const TrajectoryMessage& m : RandomWalks(config, 8, 76, 11)) demos.push_back(m.trajectory());
  discriminator::Discriminator disc(config, d, demos);
  const std::vector<TrajectoryMessage> batch =
      RandomWalks(config, c.discriminator_batch(), static_cast<int>(state.range(0)), 3);
  for (auto _ : state) {
    std::vector<TrajectoryMessage> scored = batch;
    benchmark::DoNotOptimize(disc.ScoreAndTrain(&scored));
  }
  state.SetItemsProcessed(state.iterations() * States(batch));
}
BENCHMARK(BM_DoomDiscriminatorStep)
    ->ArgNames({"length", "threads"})
    ->Args({100, 1})
    ->Args({100, 2})
    ->Args({525, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rilo::bench
