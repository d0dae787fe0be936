#include "discriminator_service/discriminator.h"

#include <gtest/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "common/error.h"
#include "env/registry/env_config.h"
#include "expert/demo_recorder.h"
#include "model/compute_threads.h"
#include "tests/testing/random_episodes.h"
#include "tests/testing/temp_path.h"
#include "trajectory_log/state_record.h"

namespace rilo::discriminator {
namespace {

env::GridConfig SmallGridF() {
  env::GridConfig c;
  c.kind = env::GridKind::kFull;
  c.moves = env::MoveStyle::kFourWay;
  c.size = 7;
  c.trap_probability = 0.0;
  return env::ValidateGridConfig(c);
}

DiscriminatorConfig SmallConfig(ImitationMethod method) {
  DiscriminatorConfig c;
  c.method = method;
  c.channels = 4;
  c.norm_groups = 2;
  c.conv_layers = 2;
  c.hidden = 32;
  c.learning_rate = 1e-3;
  return c;
}

std::vector<Trajectory> PlannerDemos(const env::GridConfig& env, int episodes,
                                     const std::string& name) {
  expert::DemoRecording recording;
  recording.env = env;
  recording.episodes = static_cast<uint64_t>(episodes);
  recording.seed = 5;
  recording.out = testing::TempPath(name);
  recording.overwrite = true;
  expert::RecordPlannerDemos(recording);
  std::vector<Trajectory> demos = LoadExpertDemos(recording.out, env);
  std::filesystem::remove(recording.out);
  return demos;
}

// Episodes of a uniformly random policy, as learner messages, in any environment.
std::vector<TrajectoryMessage> RandomEpisodes(const env::EnvConfig& env, int episodes, bool tau,
                                              uint64_t seed) {
  testing::RandomEpisodeOptions options;
  options.tau = tau;
  return testing::RandomEpisodes(env, episodes, seed, options);
}

TEST(DiscriminatorTest, TauZeroTrajectoriesPassThroughUntouched) {
  torch::manual_seed(0);
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  Discriminator d(env, SmallConfig(ImitationMethod::kCsd), PlannerDemos(env, 20, "pass.tfrecord"));
  std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 6, /*tau=*/false, 1);
  const std::vector<TrajectoryMessage> before = batch;
  const ScoreMetrics m = d.ScoreAndTrain(&batch);
  EXPECT_EQ(m.passed, 6);
  EXPECT_EQ(m.scored, 0);
  EXPECT_EQ(d.updates(), 0);
  for (size_t i = 0; i < batch.size(); ++i) {
    EXPECT_EQ(batch[i].SerializeAsString(), before[i].SerializeAsString()) << "episode " << i;
  }
}

TEST(DiscriminatorTest, EveryMethodAttachesOneFiniteRewardPerAction) {
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "every.tfrecord");
  for (ImitationMethod method : {ImitationMethod::kCsd, ImitationMethod::kSsd,
                                 ImitationMethod::kRtgd, ImitationMethod::kAtd}) {
    for (Normalization normalization : {Normalization::kFixed, Normalization::kDynamic}) {
      DiscriminatorConfig config = SmallConfig(method);
      config.normalization = normalization;
      Discriminator d(env, config, demos);
      std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 8, /*tau=*/true, 2);
      const std::vector<TrajectoryMessage> tau_zero = RandomEpisodes(env, 2, false, 3);
      batch.insert(batch.end(), tau_zero.begin(), tau_zero.end());
      const ScoreMetrics m = d.ScoreAndTrain(&batch);
      const std::string what =
          std::string(ImitationMethodName(method)) + "/" + NormalizationName(normalization);
      EXPECT_EQ(m.scored, 8) << what;
      EXPECT_EQ(m.passed, 2) << what;
      double sum = 0;
      int64_t count = 0;
      for (const TrajectoryMessage& msg : batch) {
        const Trajectory& t = msg.trajectory();
        if (!t.tau()) {
          EXPECT_EQ(t.imitation_rewards_size(), 0) << what;
          continue;
        }
        ASSERT_EQ(t.imitation_rewards_size(), t.actions_size()) << what;
        for (float r : t.imitation_rewards()) {
          EXPECT_TRUE(std::isfinite(r)) << what;
          sum += r;
          ++count;
        }
      }
      if (normalization == Normalization::kDynamic) {
        EXPECT_NEAR(sum / static_cast<double>(count), 0.0, 1e-4) << what;
      } else {
        EXPECT_NEAR(m.offset, std::log(2.0), 1e-12) << what;
      }
      EXPECT_GT(m.mean_mu, 0.0) << what;
      EXPECT_LT(m.mean_mu, 1.0) << what;
      EXPECT_EQ(d.updates(), 1) << what;
    }
  }
}

// D trained on every scored episode (0) or on a minibatch of 4 of the 16 (train_episodes).
// The minibatch learns from a quarter of the episodes per update and gets four times the
// updates (on the paper's start cells its held-out expert score was 0.68 after 450, 0.74 after
// 600; the full update's 0.72 after 150). The accuracies are means over the last 30 batches:
// one batch's few expert pairs make a single figure swing by 0.1.
class DiscriminatorSeparationTest : public ::testing::TestWithParam<int> {};

TEST_P(DiscriminatorSeparationTest, LearnsToSeparateExpertFromRandomTrajectories) {
  torch::manual_seed(0);
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 200, "separate.tfrecord");
  DiscriminatorConfig config = SmallConfig(ImitationMethod::kCsd);
  config.train_episodes = GetParam();
  Discriminator d(env, config, demos);
  const int updates = config.train_episodes == 0 ? 150 : 600;
  const int averaged = 30;
  double expert_accuracy = 0, learner_accuracy = 0;
  for (int update = 0; update < updates; ++update) {
    std::vector<TrajectoryMessage> batch =
        RandomEpisodes(env, 16, true, 100 + static_cast<uint64_t>(update));
    const ScoreMetrics m = d.ScoreAndTrain(&batch);
    if (update >= updates - averaged) {
      expert_accuracy += m.expert_accuracy / averaged;
      learner_accuracy += m.learner_accuracy / averaged;
    }
  }
  // A random step toward the goal looks like an expert step, so learner pairs cannot all be
  // told apart; an untrained D scores about 0.5 on both.
  EXPECT_GT(expert_accuracy, 0.8);
  EXPECT_GT(learner_accuracy, 0.6);
  // Held-out episodes: D scores expert pairs higher than random ones.
  Rng rng(9);
  double expert = 0, random = 0;
  int64_t expert_n = 0, random_n = 0;
  for (int i = 0; i < 20; ++i) {
    for (double p : d.PairProbabilities(demos[static_cast<size_t>(i)], rng)) {
      expert += p;
      ++expert_n;
    }
  }
  for (const TrajectoryMessage& m : RandomEpisodes(env, 20, true, 999)) {
    for (double p : d.PairProbabilities(m.trajectory(), rng)) {
      random += p;
      ++random_n;
    }
  }
  EXPECT_GT(expert / static_cast<double>(expert_n), 0.7);
  EXPECT_LT(random / static_cast<double>(random_n), 0.4);
}

INSTANTIATE_TEST_SUITE_P(TrainEpisodes, DiscriminatorSeparationTest, ::testing::Values(0, 4),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return param_info.param == 0
                                      ? std::string("All")
                                      : "Minibatch" + std::to_string(param_info.param);
                         });

// A probe of D's weights: its probabilities on a fixed trajectory's pairs.
std::vector<double> Probe(Discriminator& d, const Trajectory& t) {
  Rng rng(3);
  return d.PairProbabilities(t, rng);
}

void ExpectNear(const std::vector<double>& a, const std::vector<double>& b, double tolerance,
                const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tolerance) << what << " " << i;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double most = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    most = std::max(most, std::abs(a[i] - b[i]));
  return most;
}

// The minibatch changes which episodes D learns from, never the rewards: every episode is
// scored by the same D as in the full update, whichever group its forward pass ran in.
TEST(DiscriminatorTest, AMinibatchScoresEveryEpisodeAsTheFullUpdateDoes) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "minibatch_scores.tfrecord");
  for (ImitationMethod method : {ImitationMethod::kCsd, ImitationMethod::kAtd}) {
    DiscriminatorConfig full = SmallConfig(method);
    DiscriminatorConfig minibatch = full;
    minibatch.train_episodes = 3;
    Discriminator d_full(env, full, demos);
    Discriminator d_minibatch(env, minibatch, demos);
    std::vector<TrajectoryMessage> a = RandomEpisodes(env, 10, true, 21);
    std::vector<TrajectoryMessage> b = a;
    const ScoreMetrics m_full = d_full.ScoreAndTrain(&a);
    const ScoreMetrics m_minibatch = d_minibatch.ScoreAndTrain(&b);
    const std::string what = ImitationMethodName(method);
    EXPECT_EQ(m_full.trained, 10) << what;
    EXPECT_EQ(m_minibatch.trained, 3) << what;
    EXPECT_EQ(m_minibatch.scored, 10) << what;
    EXPECT_NEAR(m_minibatch.learner_accuracy, m_full.learner_accuracy, 1e-12) << what;
    for (size_t i = 0; i < a.size(); ++i) {
      const auto& ra = a[i].trajectory().imitation_rewards();
      const auto& rb = b[i].trajectory().imitation_rewards();
      ASSERT_EQ(ra.size(), rb.size()) << what << " episode " << i;
      for (int k = 0; k < ra.size(); ++k) {
        EXPECT_NEAR(ra[k], rb[k], 1e-5) << what << " episode " << i << " step " << k;
      }
    }
    EXPECT_EQ(d_minibatch.updates(), 1) << what;
  }
}

// With one expert demo, a minibatch update of 2 of 4 episodes must be exactly the full update
// on one of the six pairs of them, and not the update on all four.
TEST(DiscriminatorTest, AMinibatchTrainsOnItsEpisodesOnly) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  std::vector<Trajectory> demos = PlannerDemos(env, 1, "minibatch_trains.tfrecord");
  ASSERT_EQ(demos.size(), 1u);
  const std::vector<TrajectoryMessage> episodes = RandomEpisodes(env, 4, true, 31);
  const Trajectory probe = RandomEpisodes(env, 1, true, 32)[0].trajectory();
  const auto trained_on = [&](const std::vector<TrajectoryMessage>& batch, int train_episodes) {
    DiscriminatorConfig config = SmallConfig(ImitationMethod::kCsd);
    config.train_episodes = train_episodes;
    config.learning_rate = 1e-2;  // a step large enough to tell the candidates apart
    Discriminator d(env, config, demos);
    std::vector<TrajectoryMessage> copy = batch;
    d.ScoreAndTrain(&copy);
    return Probe(d, probe);
  };
  const std::vector<double> minibatch = trained_on(episodes, 2);
  const std::vector<double> all = trained_on(episodes, 0);
  int matches = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    for (size_t j = i + 1; j < episodes.size(); ++j) {
      const std::vector<double> pair = trained_on({episodes[i], episodes[j]}, 0);
      if (MaxDifference(pair, minibatch) < 1e-6) ++matches;
    }
  }
  EXPECT_EQ(matches, 1);
  EXPECT_GT(MaxDifference(all, minibatch), 1e-4);
}

TEST(DiscriminatorTest, AMinibatchAsLargeAsTheBatchIsTheFullUpdate) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "minibatch_all.tfrecord");
  DiscriminatorConfig full = SmallConfig(ImitationMethod::kRtgd);
  DiscriminatorConfig same = full;
  same.train_episodes = 6;
  Discriminator d_full(env, full, demos);
  Discriminator d_same(env, same, demos);
  for (uint64_t seed : {41, 42}) {
    std::vector<TrajectoryMessage> a = RandomEpisodes(env, 6, true, seed);
    std::vector<TrajectoryMessage> b = a;
    d_full.ScoreAndTrain(&a);
    d_same.ScoreAndTrain(&b);
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].SerializeAsString(), b[i].SerializeAsString()) << "episode " << i;
    }
  }
  ExpectNear(Probe(d_full, demos[0]), Probe(d_same, demos[0]), 0.0, "after two updates");
}

// D's update split over 2 or 3 threads (each shard on its own copy of D, gradients summed)
// is the one-thread update up to float rounding: the same rewards, the same D afterwards.
TEST(DiscriminatorTest, ShardedUpdatesMatchTheOneThreadUpdate) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "sharded.tfrecord");
  for (int train_episodes : {0, 3}) {
    const auto run = [&](int threads, std::vector<std::vector<float>>* rewards) {
      DiscriminatorConfig config = SmallConfig(ImitationMethod::kAtd);
      config.train_episodes = train_episodes;
      config.compute_threads = threads;
      Discriminator d(env, config, demos);
      double loss = 0;
      for (uint64_t seed : {51, 52, 53}) {
        std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 10, true, seed);
        loss += d.ScoreAndTrain(&batch).loss;
        for (const TrajectoryMessage& m : batch) {
          const auto& r = m.trajectory().imitation_rewards();
          rewards->emplace_back(r.begin(), r.end());
        }
      }
      std::vector<double> probe = Probe(d, demos[1]);
      probe.push_back(loss);
      return probe;
    };
    std::vector<std::vector<float>> one_rewards;
    const std::vector<double> one = run(1, &one_rewards);
    for (int threads : {2, 3}) {
      const std::string what =
          std::to_string(threads) + " threads, train_episodes " + std::to_string(train_episodes);
      std::vector<std::vector<float>> rewards;
      ExpectNear(run(threads, &rewards), one, 1e-5, what);
      ASSERT_EQ(rewards.size(), one_rewards.size()) << what;
      for (size_t i = 0; i < rewards.size(); ++i) {
        ASSERT_EQ(rewards[i].size(), one_rewards[i].size()) << what;
        for (size_t k = 0; k < rewards[i].size(); ++k) {
          EXPECT_NEAR(rewards[i][k], one_rewards[i][k], 1e-4) << what << " episode " << i;
        }
      }
    }
  }
}

// Each episode of `a` has one reward per action, and `b`'s are the same up to float rounding
// (a forward pass without gradients takes other kernels than one with them).
void ExpectSameRewards(const std::vector<TrajectoryMessage>& a,
                       const std::vector<TrajectoryMessage>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& ra = a[i].trajectory().imitation_rewards();
    const auto& rb = b[i].trajectory().imitation_rewards();
    ASSERT_EQ(ra.size(), a[i].trajectory().actions_size()) << what << " " << i;
    ASSERT_EQ(ra.size(), rb.size()) << what << " " << i;
    for (int k = 0; k < ra.size(); ++k) EXPECT_NEAR(ra[k], rb[k], 1e-5) << what << " " << i;
  }
}

// The halves a scorer pipeline uses: Score attaches the rewards ScoreAndTrain would (D before
// its step) and leaves D as it is; Train takes the step ScoreAndTrain takes and attaches
// nothing; a scoring-only copy given Train's weights scores as the trained D does.
TEST(DiscriminatorTest, ScoreAndTrainApartAreScoreAndTrainTogether) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "halves.tfrecord");
  for (int train_episodes : {0, 3}) {
    const std::string what = "train_episodes " + std::to_string(train_episodes);
    DiscriminatorConfig config = SmallConfig(ImitationMethod::kCsd);  // pairs without draws
    config.train_episodes = train_episodes;
    Discriminator together(env, config, demos);
    Discriminator trainer(env, config, demos);
    std::unique_ptr<Discriminator> scorer = Discriminator::ForScoring(env, config);
    DiscriminatorUpdate update;
    trainer.WriteUpdate(&update);
    EXPECT_EQ(update.version(), 0) << what;
    scorer->ApplyUpdate(update);

    const std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 8, true, 51);
    std::vector<TrajectoryMessage> a = batch, scored = batch, trained = batch;
    together.ScoreAndTrain(&a);
    scorer->Score(&scored);
    const ScoreMetrics m = trainer.Train(&trained);
    EXPECT_EQ(m.scored, 0) << what;
    EXPECT_EQ(m.trained, train_episodes == 0 ? 8 : train_episodes) << what;
    EXPECT_EQ(trainer.updates(), 1) << what;
    EXPECT_EQ(scorer->updates(), 0) << what;
    ExpectSameRewards(a, scored, what);
    for (size_t i = 0; i < batch.size(); ++i) {
      EXPECT_EQ(trained[i].trajectory().imitation_rewards_size(), 0) << what << " " << i;
    }
    // The scorer's D did not move; given the trainer's weights it is the trained D.
    const Trajectory probe = RandomEpisodes(env, 1, true, 52)[0].trajectory();
    const std::vector<double> before = Probe(*scorer, probe);
    trainer.WriteUpdate(&update);
    EXPECT_EQ(update.version(), 1) << what;
    scorer->ApplyUpdate(update);
    EXPECT_EQ(scorer->updates(), 1) << what;
    ExpectNear(Probe(*scorer, probe), Probe(together, probe), 0.0, what + ", after the step");
    EXPECT_GT(MaxDifference(before, Probe(*scorer, probe)), 1e-6) << what << ": D did not move";
  }
}

// train_every = 3: D steps on batches 0, 3, 6, ... with the paper's update (the same step as a
// D that trains on every batch takes on batch 0) and scores the batches between with its
// weights as they are, as a scorer's copy of D would; Train leaves a skipped batch alone. A
// checkpoint keeps the count of batches offered, so a resumed D steps where it would have.
TEST(DiscriminatorTest, TrainEveryStepsOnOneBatchOfEveryNAndScoresTheRest) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 20, "every_n.tfrecord");
  const Trajectory probe = RandomEpisodes(env, 1, true, 70)[0].trajectory();
  DiscriminatorConfig config = SmallConfig(ImitationMethod::kCsd);  // pairs without draws
  config.train_every = 3;
  Discriminator every(env, config, demos);
  Discriminator reference(env, SmallConfig(ImitationMethod::kCsd), demos);
  std::unique_ptr<Discriminator> scorer = Discriminator::ForScoring(env, config);
  std::string after_skip;
  for (int b = 0; b < 7; ++b) {
    const std::string what = "batch " + std::to_string(b);
    const std::vector<TrajectoryMessage> batch =
        RandomEpisodes(env, 8, true, 71 + static_cast<uint64_t>(b));
    std::vector<TrajectoryMessage> a = batch, scored = batch;
    DiscriminatorUpdate update;
    every.WriteUpdate(&update);
    scorer->ApplyUpdate(update);
    scorer->Score(&scored);
    const std::vector<double> before = Probe(every, probe);
    const ScoreMetrics m = every.ScoreAndTrain(&a);
    const bool steps = b % 3 == 0;
    EXPECT_EQ(m.scored, 8) << what;
    EXPECT_EQ(m.trained, steps ? 8 : 0) << what;
    EXPECT_EQ(every.updates(), b / 3 + 1) << what;
    EXPECT_EQ(every.offered(), b + 1) << what;
    if (steps) {
      EXPECT_GT(MaxDifference(before, Probe(every, probe)), 1e-6) << what << ": D did not move";
    } else {
      ExpectNear(Probe(every, probe), before, 0.0, what + ": D moved on a skipped batch");
    }
    // Every batch's rewards come from D before any step on it: the scorer's copy's rewards.
    ExpectSameRewards(a, scored, what);
    if (b == 0) {
      std::vector<TrajectoryMessage> r = batch;
      reference.ScoreAndTrain(&r);
      ExpectNear(Probe(every, probe), Probe(reference, probe), 0.0, "the first step");
    }
    if (b == 1) after_skip = every.SaveCheckpoint();
  }

  // Resumed after batch 1 (one step, two batches offered): batch 2 is skipped, batch 3 steps.
  Discriminator resumed(env, config, demos);
  resumed.LoadCheckpoint(after_skip);
  EXPECT_EQ(resumed.offered(), 2);
  for (int b = 2; b <= 3; ++b) {
    std::vector<TrajectoryMessage> batch =
        RandomEpisodes(env, 8, true, 71 + static_cast<uint64_t>(b));
    resumed.ScoreAndTrain(&batch);
    EXPECT_EQ(resumed.updates(), b < 3 ? 1 : 2) << "resumed, batch " << b;
  }

  // Train alone (the discriminator with scorers): a skipped batch is left as it came.
  config.train_every = 2;
  Discriminator trainer(env, config, demos);
  for (int b = 0; b < 3; ++b) {
    const std::vector<TrajectoryMessage> batch =
        RandomEpisodes(env, 8, true, 81 + static_cast<uint64_t>(b));
    std::vector<TrajectoryMessage> t = batch;
    const std::vector<double> before = Probe(trainer, probe);
    const ScoreMetrics m = trainer.Train(&t);
    EXPECT_EQ(m.trained, b == 1 ? 0 : 8) << "Train, batch " << b;
    EXPECT_EQ(trainer.updates(), b == 0 ? 1 : b) << "Train, batch " << b;
    if (b == 1) ExpectNear(Probe(trainer, probe), before, 0.0, "Train on a skipped batch");
    for (size_t i = 0; i < t.size(); ++i) {
      EXPECT_EQ(t[i].SerializeAsString(), batch[i].SerializeAsString())
          << "Train " << b << " " << i;
    }
  }
}

TEST(DiscriminatorTest, AScorersCopyRefusesWeightsOfAnotherShapeAndCannotTrain) {
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  DiscriminatorConfig config = SmallConfig(ImitationMethod::kAtd);
  DiscriminatorConfig wider = config;
  wider.channels = 8;
  std::unique_ptr<Discriminator> scorer = Discriminator::ForScoring(env, config);
  std::unique_ptr<Discriminator> other = Discriminator::ForScoring(env, wider);
  const Trajectory probe = RandomEpisodes(env, 1, true, 61)[0].trajectory();
  const std::vector<double> before = Probe(*scorer, probe);
  DiscriminatorUpdate update;
  other->WriteUpdate(&update);
  EXPECT_THROW(scorer->ApplyUpdate(update), InputError);
  scorer->WriteUpdate(&update);
  update.set_version(-3);
  EXPECT_THROW(scorer->ApplyUpdate(update), InputError);
  ExpectNear(Probe(*scorer, probe), before, 0.0, "after refused weights");
  std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 2, true, 62);
  EXPECT_THROW(scorer->Train(&batch), InputError);
}

TEST(DiscriminatorTest, CheckpointRoundTripRestoresScores) {
  torch::manual_seed(0);
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 30, "ckpt.tfrecord");
  Discriminator d(env, SmallConfig(ImitationMethod::kAtd), demos);
  std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 8, true, 4);
  d.ScoreAndTrain(&batch);
  const std::string saved = d.SaveCheckpoint();
  Rng rng_a(3);
  const std::vector<double> at_save = d.PairProbabilities(demos[0], rng_a);
  for (int i = 0; i < 3; ++i) {
    batch = RandomEpisodes(env, 8, true, 5 + static_cast<uint64_t>(i));
    d.ScoreAndTrain(&batch);
  }
  Rng rng_b(3);
  EXPECT_NE(d.PairProbabilities(demos[0], rng_b), at_save);
  Discriminator restored(env, SmallConfig(ImitationMethod::kAtd), demos);
  restored.LoadCheckpoint(saved);
  EXPECT_EQ(restored.updates(), 1);
  Rng rng_c(3);
  EXPECT_EQ(restored.PairProbabilities(demos[0], rng_c), at_save);

  DiscriminatorConfig wider = SmallConfig(ImitationMethod::kAtd);
  wider.hidden = 48;
  Discriminator other(env, wider, demos);
  EXPECT_THROW(other.LoadCheckpoint(saved), InputError);
  EXPECT_THROW(restored.LoadCheckpoint("not a checkpoint"), InputError);
}

TEST(DiscriminatorTest, RefusesDemosOfAnotherEnvironment) {
  env::GridConfig p;
  p.kind = env::GridKind::kPartial;
  p.moves = env::MoveStyle::kFourWay;
  p = env::ValidateGridConfig(p);
  expert::DemoRecording recording;
  recording.env = p;
  recording.episodes = 3;
  recording.out = testing::TempPath("grid-p.tfrecord");
  recording.overwrite = true;
  expert::RecordPlannerDemos(recording);
  env::GridConfig f;
  f.kind = env::GridKind::kFull;
  f = env::ValidateGridConfig(f);
  try {
    LoadExpertDemos(recording.out, f);
    FAIL() << "grid-p demos accepted for a grid-f run";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("holds grid-p"), std::string::npos) << what;
    EXPECT_NE(what.find("this run is grid-f"), std::string::npos) << what;
  }
  std::filesystem::remove(recording.out);
}

// doom-myway: small frames, short episodes from the dense spawns.
env::doom::DoomConfig SmallDoom() {
  env::doom::DoomConfig d;
  d.spawn = env::doom::SpawnRule::kDense;
  d.frame_width = 16;
  d.frame_height = 12;
  d.timeout_tics = 200;  // 50 actions
  return d;
}

// The paper's ViZDoom D on frames drawn again from poses: every method scores every action,
// and D learns to tell the geodesic expert's frames from a random walk's.
class DiscriminatorDoomTest : public ::testing::TestWithParam<ImitationMethod> {};

TEST_P(DiscriminatorDoomTest, ScoresEveryActionAndSeparatesTheExpertFromARandomWalk) {
  torch::manual_seed(0);
  model::UseOneComputeThread();
  const env::doom::DoomConfig doom = SmallDoom();
  expert::DemoRecording recording;
  recording.env = doom;
  recording.episodes = 20;
  recording.seed = 5;
  recording.out = testing::TempPath("doom-demos.tfrecord");
  recording.overwrite = true;
  expert::RecordGeodesicDemos(recording);
  const std::vector<Trajectory> demos = LoadExpertDemos(recording.out, doom);
  std::filesystem::remove(recording.out);
  ASSERT_EQ(demos.size(), 20u);
  DiscriminatorConfig config = SmallConfig(GetParam());
  config.encoder = model::Encoder::kPixels;
  config.conv_layers = 2;
  config.hidden = 16;
  config.pairs.atd_pairs_per_step = 4;
  config.normalization = Normalization::kDynamic;
  Discriminator d(doom, config, demos);
  const int updates = 300;
  for (int update = 0; update < updates; ++update) {
    std::vector<TrajectoryMessage> batch =
        RandomEpisodes(doom, 4, true, 100 + static_cast<uint64_t>(update));
    const ScoreMetrics m = d.ScoreAndTrain(&batch);
    EXPECT_EQ(m.scored, 4);
    for (const TrajectoryMessage& t : batch) {
      ASSERT_EQ(t.trajectory().imitation_rewards_size(), t.trajectory().actions_size());
      for (float r : t.trajectory().imitation_rewards()) ASSERT_TRUE(std::isfinite(r));
    }
  }
  // Held-out episodes: D's mean probability on the expert's pairs against a random walk's.
  Rng rng(9);
  double expert = 0, random = 0;
  int64_t expert_n = 0, random_n = 0;
  for (size_t i = 0; i < 10; ++i) {
    for (double p : d.PairProbabilities(demos[i], rng)) {
      expert += p;
      ++expert_n;
    }
  }
  for (const TrajectoryMessage& m : RandomEpisodes(doom, 10, true, 999)) {
    for (double p : d.PairProbabilities(m.trajectory(), rng)) {
      random += p;
      ++random_n;
    }
  }
  // An untrained D gives both about 0.5. Over D's seeds 1 to 4 and both methods the gap was
  // 0.13 to 0.35 (0.32 and 0.30 at seed 1, this test's); a step's own accuracies swing too
  // much on 4 episodes a step to assert on.
  EXPECT_GT(expert / static_cast<double>(expert_n) - random / static_cast<double>(random_n), 0.1);
}

INSTANTIATE_TEST_SUITE_P(Methods, DiscriminatorDoomTest,
                         ::testing::Values(ImitationMethod::kCsd, ImitationMethod::kAtd),
                         [](const ::testing::TestParamInfo<ImitationMethod>& method) {
                           return std::string(ImitationMethodName(method.param));
                         });

TEST(DiscriminatorDoomDemosTest, RefusesGridDemosAndGridTrajectories) {
  const env::GridConfig grid = SmallGridF();
  const std::vector<Trajectory> grid_demos = PlannerDemos(grid, 3, "grid-for-doom.tfrecord");
  expert::DemoRecording recording;
  recording.env = grid;
  recording.episodes = 3;
  recording.out = testing::TempPath("grid-demos-for-doom.tfrecord");
  recording.overwrite = true;
  expert::RecordPlannerDemos(recording);
  try {
    LoadExpertDemos(recording.out, SmallDoom());
    FAIL() << "grid-f demos accepted for a doom-myway run";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("holds grid-f 7x7"), std::string::npos) << what;
    EXPECT_NE(what.find("this run is doom-myway"), std::string::npos) << what;
  }
  std::filesystem::remove(recording.out);
  DiscriminatorConfig config = SmallConfig(ImitationMethod::kCsd);
  config.encoder = model::Encoder::kPixels;
  EXPECT_THROW(Discriminator(SmallDoom(), config, grid_demos), InputError);
}

TEST(DiscriminatorTest, RejectsATrajectoryOffTheMap) {
  const env::GridConfig env = SmallGridF();
  Discriminator d(env, SmallConfig(ImitationMethod::kSsd), PlannerDemos(env, 5, "off.tfrecord"));
  std::vector<TrajectoryMessage> batch = RandomEpisodes(env, 2, true, 6);
  batch[1].mutable_trajectory()->set_positions(0, 49);  // a 7x7 map has cells 0..48
  EXPECT_THROW(d.ScoreAndTrain(&batch), InputError);
}

}  // namespace
}  // namespace rilo::discriminator

namespace rilo::discriminator {
namespace {

// Sizes beyond the policy network's bounds are refused with the accepted ranges, instead of
// failing to allocate (--disc-channels 100000 used to be accepted).
TEST(DiscriminatorConfigTest, SizesAreBounded) {
  DiscriminatorConfig config;
  EXPECT_NO_THROW(ValidateDiscriminatorConfig(config));
  config.channels = 100000;
  try {
    ValidateDiscriminatorConfig(config);
    FAIL() << "channels 100000 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("channels 1 to 1024"), std::string::npos) << e.what();
  }
  config = DiscriminatorConfig{};
  config.hidden = 100000;
  EXPECT_THROW(ValidateDiscriminatorConfig(config), InputError);
}

// Validation refuses `config` with a message that names `field = value` and what is accepted.
void ExpectRefused(const DiscriminatorConfig& config, const std::string& field, int value,
                   const std::string& accepted) {
  try {
    ValidateDiscriminatorConfig(config);
    FAIL() << field << " " << value << " accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(field + " = " + std::to_string(value)), std::string::npos) << what;
    EXPECT_NE(what.find("accepted: " + accepted), std::string::npos) << what;
  }
}

TEST(DiscriminatorConfigTest, TrainEveryIsBounded) {
  DiscriminatorConfig config;
  config.train_every = kMaxTrainEvery;
  EXPECT_NO_THROW(ValidateDiscriminatorConfig(config));
  for (int bad : {0, -2, kMaxTrainEvery + 1}) {
    config.train_every = bad;
    ExpectRefused(config, "train_every", bad, "1");
  }
}

TEST(DiscriminatorConfigTest, TrainEpisodesAreBounded) {
  DiscriminatorConfig config;
  config.train_episodes = kMaxTrainEpisodes;
  EXPECT_NO_THROW(ValidateDiscriminatorConfig(config));
  config.compute_threads = kMaxComputeThreads + 1;
  EXPECT_THROW(ValidateDiscriminatorConfig(config), InputError);
  config.compute_threads = 0;
  EXPECT_THROW(ValidateDiscriminatorConfig(config), InputError);
  config.compute_threads = 1;
  for (int bad : {-1, kMaxTrainEpisodes + 1}) {
    config.train_episodes = bad;
    ExpectRefused(config, "train_episodes", bad, "0");
  }
}

}  // namespace
}  // namespace rilo::discriminator
