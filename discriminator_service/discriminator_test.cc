#include "discriminator_service/discriminator.h"

#include <gtest/gtest.h>

#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "env/grid_world.h"
#include "expert/demo_recorder.h"
#include "model/compute_threads.h"
#include "tests/testing/temp_path.h"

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

// Episodes of a uniformly random policy, as learner messages.
std::vector<TrajectoryMessage> RandomEpisodes(const env::GridConfig& env, int episodes, bool tau,
                                              uint64_t seed) {
  env::GridWorld world(env, seed);
  Rng rng(seed);
  std::vector<TrajectoryMessage> out;
  for (int e = 0; e < episodes; ++e) {
    world.Reset();
    TrajectoryMessage m;
    Trajectory* t = m.mutable_trajectory();
    trajlog::BeginGridTrajectory(world.map(), t);
    t->set_tau(tau);
    env::StepResult r;
    do {
      const int action = static_cast<int>(rng.Uniform(static_cast<uint32_t>(world.num_actions())));
      r = world.Step(action);
      t->add_positions(world.agent());
      t->add_actions(action);
      t->add_rewards(r.reward);
    } while (!r.done());
    t->set_outcome(trajlog::ToProtoOutcome(r.outcome));
    out.push_back(m);
  }
  return out;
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

TEST(DiscriminatorTest, LearnsToSeparateExpertFromRandomTrajectories) {
  torch::manual_seed(0);
  model::UseOneComputeThread();
  const env::GridConfig env = SmallGridF();
  const std::vector<Trajectory> demos = PlannerDemos(env, 200, "separate.tfrecord");
  Discriminator d(env, SmallConfig(ImitationMethod::kCsd), demos);
  ScoreMetrics last;
  for (int update = 0; update < 150; ++update) {
    std::vector<TrajectoryMessage> batch =
        RandomEpisodes(env, 16, true, 100 + static_cast<uint64_t>(update));
    last = d.ScoreAndTrain(&batch);
  }
  // A random step toward the goal looks like an expert step, so learner pairs cannot all be
  // told apart; an untrained D scores about 0.5 on both.
  EXPECT_GT(last.expert_accuracy, 0.8);
  EXPECT_GT(last.learner_accuracy, 0.6);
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

}  // namespace
}  // namespace rilo::discriminator
