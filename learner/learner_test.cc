#include "learner/learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "common/error.h"
#include "env/grid_world.h"
#include "learner/schedule.h"
#include "model/test_networks.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::learner {
namespace {

env::GridConfig Grid() {
  env::GridConfig g;
  g.size = 7;
  g.reward = env::RewardKind::kDense;
  return g;
}

model::PolicyNetworkConfig Network() { return model::testing::TinyNetwork(7, 4); }

// Random-walk episodes with uniform behaviour log-probabilities.
std::vector<TrajectoryMessage> Episodes(int count, uint64_t seed) {
  env::GridWorld world(Grid(), seed);
  Rng rng(seed);
  std::vector<TrajectoryMessage> out;
  for (int i = 0; i < count; ++i) {
    world.Reset();
    TrajectoryMessage m;
    trajlog::BeginGridTrajectory(world.map(), m.mutable_trajectory());
    env::StepResult r;
    do {
      const int a = static_cast<int>(rng.Uniform(4));
      r = world.Step(a);
      m.mutable_trajectory()->add_actions(a);
      m.mutable_trajectory()->add_rewards(r.reward);
      m.mutable_trajectory()->add_positions(world.agent());
      m.add_behaviour_log_probs(std::log(0.25f));
    } while (!r.done());
    m.mutable_trajectory()->set_outcome(trajlog::ToProtoOutcome(r.outcome));
    out.push_back(m);
  }
  return out;
}

TEST(LearnerTest, CheckpointRoundTripContinuesBitExactly) {
  Learner a(Grid(), Network(), LearnerConfig{}, 7);
  for (int i = 0; i < 3; ++i) a.Update(Episodes(8, 10 + i));
  const std::string bytes = a.SaveCheckpoint({{"env_steps", 1234}});

  Learner b(Grid(), Network(), LearnerConfig{}, 99);  // other initial weights
  const auto counters = b.LoadCheckpoint(bytes);
  EXPECT_EQ(counters.at("env_steps"), 1234);
  EXPECT_EQ(b.version(), a.version());
  EXPECT_EQ(b.success_rate(), a.success_rate());

  const auto batch = Episodes(8, 20);
  a.Update(batch);
  b.Update(batch);
  PolicyUpdate wa;
  PolicyUpdate wb;
  a.MakePolicyUpdate(&wa);
  b.MakePolicyUpdate(&wb);
  ASSERT_EQ(wa.tensors_size(), wb.tensors_size());
  for (int i = 0; i < wa.tensors_size(); ++i) {
    EXPECT_EQ(wa.tensors(i).data(), wb.tensors(i).data()) << wa.names(i);  // same bytes
  }
  EXPECT_EQ(wa.version(), wb.version());
}

TEST(LearnerTest, DamagedCheckpointsAreRefused) {
  Learner a(Grid(), Network(), LearnerConfig{}, 7);
  std::string bytes = a.SaveCheckpoint({});
  Learner b(Grid(), Network(), LearnerConfig{}, 7);
  EXPECT_THROW(b.LoadCheckpoint(bytes.substr(0, bytes.size() / 2)), InputError);
  model::PolicyNetworkConfig wider = Network();
  wider.hidden = 32;
  Learner c(Grid(), wider, LearnerConfig{}, 7);
  EXPECT_THROW(c.LoadCheckpoint(bytes), InputError);
}

TEST(LearnerTest, BadTrajectoriesAreRefusedNamingTheProblem) {
  Learner a(Grid(), Network(), LearnerConfig{}, 7);
  TrajectoryMessage good = Episodes(1, 3)[0];
  a.CheckTrajectory(good);
  TrajectoryMessage nan = good;
  nan.mutable_trajectory()->set_rewards(0, std::nanf(""));
  EXPECT_THROW(a.CheckTrajectory(nan), InputError);
  TrajectoryMessage bad_action = good;
  bad_action.mutable_trajectory()->set_actions(0, 9);
  EXPECT_THROW(a.CheckTrajectory(bad_action), InputError);
  TrajectoryMessage short_log_probs = good;
  short_log_probs.clear_behaviour_log_probs();
  EXPECT_THROW(a.CheckTrajectory(short_log_probs), InputError);
  TrajectoryMessage short_imitation = good;
  short_imitation.mutable_trajectory()->set_tau(true);
  short_imitation.mutable_trajectory()->add_imitation_rewards(0.5f);
  short_imitation.mutable_trajectory()->add_imitation_rewards(0.5f);
  if (good.trajectory().actions_size() != 2) {
    EXPECT_THROW(a.CheckTrajectory(short_imitation), InputError);
  }
  TrajectoryMessage nan_imitation = good;
  for (int s = 0; s < good.trajectory().actions_size(); ++s) {
    nan_imitation.mutable_trajectory()->add_imitation_rewards(s == 0 ? std::nanf("") : 0.0f);
  }
  EXPECT_THROW(a.CheckTrajectory(nan_imitation), InputError);
  EXPECT_THROW(a.Update({good, nan}), InputError);
  EXPECT_EQ(a.version(), 0);  // no update happened
}

TEST(LearnerTest, ImitationRewardsOfTauEpisodesChangeTheUpdate) {
  std::vector<TrajectoryMessage> plain = Episodes(8, 30);
  std::vector<TrajectoryMessage> scored = plain;
  for (size_t i = 0; i < scored.size(); i += 2) {  // every other episode has tau = 1
    Trajectory* t = scored[i].mutable_trajectory();
    t->set_tau(true);
    for (int s = 0; s < t->actions_size(); ++s) t->add_imitation_rewards(s % 2 ? 0.75f : -0.25f);
  }
  double imitation = 0;
  for (size_t i = 0; i < scored.size(); i += 2) {
    for (float r : scored[i].trajectory().imitation_rewards()) imitation += r;
  }
  for (size_t i = 0; i < plain.size(); i += 2) {  // the same tau bits (policy input), no r_imt
    plain[i].mutable_trajectory()->set_tau(true);
  }
  Learner a(Grid(), Network(), LearnerConfig{}, 7);
  Learner b(Grid(), Network(), LearnerConfig{}, 7);
  const UpdateMetrics ma = a.Update(plain);
  const UpdateMetrics mb = b.Update(scored);
  EXPECT_DOUBLE_EQ(ma.tau_rate, 0.5);
  EXPECT_DOUBLE_EQ(ma.mean_imitation_return, 0.0);
  EXPECT_NEAR(mb.mean_imitation_return, imitation / 4, 1e-5);
  EXPECT_DOUBLE_EQ(ma.mean_return, mb.mean_return);  // env returns only
  PolicyUpdate wa, wb;
  a.MakePolicyUpdate(&wa);
  b.MakePolicyUpdate(&wb);
  bool differ = false;
  for (int i = 0; i < wa.tensors_size(); ++i)
    differ |= wa.tensors(i).data() != wb.tensors(i).data();
  EXPECT_TRUE(differ) << "imitation rewards did not reach the update";

  // With imitation_weight 0 the imitation rewards are ignored: the same update as without.
  LearnerConfig no_imitation;
  no_imitation.imitation_weight = 0.0;
  Learner c(Grid(), Network(), no_imitation, 7);
  c.Update(scored);
  PolicyUpdate wc;
  c.MakePolicyUpdate(&wc);
  for (int i = 0; i < wa.tensors_size(); ++i) {
    EXPECT_EQ(wa.tensors(i).data(), wc.tensors(i).data()) << wa.names(i);
  }
}

TEST(LearnerTest, ScheduleFunction) {
  EXPECT_DOUBLE_EQ(LinearSchedule(1.0, 0.0, 0, 5), 1.0);  // no decay
  EXPECT_DOUBLE_EQ(LinearSchedule(1.0, 0.0, 100, 0), 1.0);
  EXPECT_DOUBLE_EQ(LinearSchedule(1.0, 0.0, 100, 25), 0.75);
  EXPECT_DOUBLE_EQ(LinearSchedule(1.0, 0.0, 100, 100), 0.0);
  EXPECT_DOUBLE_EQ(LinearSchedule(1.0, 0.0, 100, 1000), 0.0);
}

TEST(LearnerTest, LearningRateAndEntropyFollowTheirSchedulesOverLearnedSteps) {
  LearnerConfig config;
  config.learning_rate = 1e-3;
  config.learning_rate_end = 1e-4;
  config.learning_rate_decay_steps = 200;
  config.entropy_coef = 0.05;
  config.entropy_coef_end = 0.0;
  config.entropy_decay_steps = 100;
  Learner a(Grid(), Network(), config, 7);
  uint64_t steps = 0;
  for (int i = 0; i < 6; ++i) {
    const UpdateMetrics m = a.Update(Episodes(8, 30 + i));
    EXPECT_DOUBLE_EQ(m.learning_rate, LinearSchedule(1e-3, 1e-4, 200, steps));
    EXPECT_DOUBLE_EQ(m.entropy_coef, LinearSchedule(0.05, 0.0, 100, steps));
    steps += static_cast<uint64_t>(m.states);
    EXPECT_EQ(a.learned_steps(), steps);
  }
  // The schedules' position survives a checkpoint.
  Learner b(Grid(), Network(), config, 8);
  b.LoadCheckpoint(a.SaveCheckpoint({}));
  EXPECT_EQ(b.learned_steps(), steps);
}

TEST(LearnerTest, SuccessRateAverageFollowsOutcomes) {
  LearnerConfig config;
  config.success_rate_step = 0.5;
  Learner a(Grid(), Network(), config, 7);
  std::vector<TrajectoryMessage> batch = Episodes(2, 4);
  for (auto& m : batch) m.mutable_trajectory()->set_outcome(OUTCOME_GOAL);
  a.Update(batch);
  EXPECT_DOUBLE_EQ(a.success_rate(), 0.75);  // 0 -> 0.5 -> 0.75
}

// The weights of a learner as floats, in parameter order.
std::vector<float> WeightsOf(const Learner& learner) {
  PolicyUpdate update;
  learner.MakePolicyUpdate(&update);
  std::vector<float> out;
  for (const auto& t : update.tensors()) {
    const size_t n = t.data().size() / sizeof(float);
    const size_t at = out.size();
    out.resize(at + n);
    std::memcpy(out.data() + at, t.data().data(), n * sizeof(float));
  }
  return out;
}

double MaxDifference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double most = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    most = std::max(most, static_cast<double>(std::abs(a[i] - b[i])));
  }
  return most;
}

// A sharded update computes the whole batch's gradient: the same updates on 2 and 3 threads
// land where one thread does, up to float rounding, for both heads. A shard that normalized
// its loss or its advantages by its own states, or lost a shard's gradient, moves the weights
// elsewhere (the one-thread learner differs from a differently seeded one by about 1e-3 here).
TEST(LearnerTest, ShardedUpdatesMatchTheOneThreadUpdate) {
  for (const model::HeadKind head : {model::HeadKind::kFeedForward, model::HeadKind::kLstm}) {
    const model::PolicyNetworkConfig network = model::testing::TinyNetwork(7, 4, 4, head);
    LearnerConfig config;
    config.learning_rate = 1e-3;
    std::vector<std::vector<float>> weights;
    std::vector<UpdateMetrics> metrics;
    // {threads, pieces}: one shard per thread, then more pieces than threads, taken from a
    // queue by whichever thread is free.
    const std::vector<std::pair<int, int>> splits = {{1, 0}, {2, 0}, {3, 0},
                                                     {2, 4}, {1, 3}, {2, 2}};
    for (const auto& [threads, pieces] : splits) {
      config.compute_threads = threads;
      config.update_pieces = pieces;
      Learner learner(Grid(), network, config, 7);
      UpdateMetrics m;
      for (int i = 0; i < 3; ++i) m = learner.Update(Episodes(9, 30 + i));
      weights.push_back(WeightsOf(learner));
      metrics.push_back(m);
    }
    for (size_t k = 1; k < weights.size(); ++k) {
      EXPECT_LT(MaxDifference(weights[k], weights[0]), 2e-5)
          << "threads " << splits[k].first << ", pieces " << splits[k].second;
      EXPECT_NEAR(metrics[k].policy_loss, metrics[0].policy_loss, 1e-5);
      EXPECT_NEAR(metrics[k].value_loss, metrics[0].value_loss, 1e-5);
      EXPECT_NEAR(metrics[k].entropy, metrics[0].entropy, 1e-5);
      EXPECT_NEAR(metrics[k].grad_norm, metrics[0].grad_norm, 1e-5);
      EXPECT_EQ(metrics[k].states, metrics[0].states);
    }
  }
}

// Pieces go to whichever thread is free, but each piece has its own network and the
// gradients are summed in piece order: the same update, bit for bit, however the threads
// took them (two threads sharing one network's gradients would race and differ).
TEST(LearnerTest, QueuedPiecesGiveTheSameUpdateEveryTime) {
  const model::PolicyNetworkConfig network =
      model::testing::TinyNetwork(7, 4, 4, model::HeadKind::kFeedForward);
  LearnerConfig config;
  config.learning_rate = 1e-3;
  config.compute_threads = 2;
  config.update_pieces = 5;
  std::vector<std::vector<float>> weights;
  for (int run = 0; run < 4; ++run) {
    Learner learner(Grid(), network, config, 7);
    for (int i = 0; i < 3; ++i) learner.Update(Episodes(9, 30 + i));
    weights.push_back(WeightsOf(learner));
  }
  for (size_t k = 1; k < weights.size(); ++k) EXPECT_EQ(MaxDifference(weights[k], weights[0]), 0.0);
}

// A window at least as long as every episode is the whole-episode update, step for step.
TEST(LearnerTest, AnUnrollWindowCoveringTheEpisodesIsTheWholeEpisodeUpdate) {
  for (const model::HeadKind head : {model::HeadKind::kFeedForward, model::HeadKind::kLstm}) {
    const model::PolicyNetworkConfig network = model::testing::TinyNetwork(7, 4, 4, head);
    LearnerConfig config;
    config.learning_rate = 1e-3;
    std::vector<std::vector<float>> weights;
    for (const int unroll : {0, 1000}) {
      config.unroll_length = unroll;
      Learner learner(Grid(), network, config, 7);
      for (int i = 0; i < 3; ++i) EXPECT_EQ(learner.Update(Episodes(9, 30 + i)).optimizer_steps, 1);
      weights.push_back(WeightsOf(learner));
    }
    EXPECT_EQ(MaxDifference(weights[0], weights[1]), 0.0);
  }
}

// Windows of 2 actions: one optimizer step per window of the longest episode, the version
// still one per update, every state learned once; sharded across threads as the whole
// update is (the shards change from window to window as episodes end), and a different
// update from the whole-episode one.
TEST(LearnerTest, UnrolledUpdatesStepOncePerWindow) {
  for (const model::HeadKind head : {model::HeadKind::kFeedForward, model::HeadKind::kLstm}) {
    const model::PolicyNetworkConfig network = model::testing::TinyNetwork(7, 4, 4, head);
    LearnerConfig config;
    config.learning_rate = 1e-3;
    const std::vector<TrajectoryMessage> batch = Episodes(9, 40);
    int64_t longest = 0, states = 0;
    for (const TrajectoryMessage& m : batch) {
      longest = std::max<int64_t>(longest, m.trajectory().actions_size());
      states += m.trajectory().actions_size();
    }
    ASSERT_GE(longest, 4);
    std::vector<std::vector<float>> weights;
    for (const int threads : {1, 2}) {
      config.unroll_length = 2;
      config.compute_threads = threads;
      Learner learner(Grid(), network, config, 7);
      const UpdateMetrics m = learner.Update(batch);
      EXPECT_EQ(m.optimizer_steps, (longest + 1) / 2);
      EXPECT_EQ(m.states, states);
      EXPECT_EQ(learner.version(), 1);
      EXPECT_EQ(learner.learned_steps(), static_cast<uint64_t>(states));
      EXPECT_TRUE(std::isfinite(m.policy_loss) && std::isfinite(m.value_loss) && m.entropy > 0);
      weights.push_back(WeightsOf(learner));
    }
    EXPECT_LT(MaxDifference(weights[0], weights[1]), 2e-5);
    config.unroll_length = 0;
    config.compute_threads = 1;
    Learner whole(Grid(), network, config, 7);
    whole.Update(batch);
    EXPECT_GT(MaxDifference(weights[0], WeightsOf(whole)), 1e-4);
  }
  LearnerConfig bad;
  bad.unroll_length = -1;
  try {
    Learner learner(Grid(), Network(), bad, 7);
    ADD_FAILURE() << "unroll_length -1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unroll_length"), std::string::npos) << e.what();
  }
}

// normalize_advantages false (rilo train's raw_advantages, Pathak's A3C) reaches the policy
// gradient: the same batch moves the weights elsewhere than the normalized update does.
TEST(LearnerTest, RawAdvantagesChangeTheUpdate) {
  std::vector<std::vector<float>> weights;
  for (const bool normalize : {true, false}) {
    LearnerConfig config;
    config.learning_rate = 1e-3;
    config.normalize_advantages = normalize;
    Learner learner(Grid(), Network(), config, 7);
    for (int i = 0; i < 2; ++i) learner.Update(Episodes(9, 50 + i));
    weights.push_back(WeightsOf(learner));
  }
  EXPECT_GT(MaxDifference(weights[0], weights[1]), 1e-4);
}

TEST(LearnerTest, ComputeThreadsAndPiecesOutsideTheirRangeAreRefused) {
  // Each bad config must be refused with an error naming its field.
  const auto expect_refused = [](const LearnerConfig& config, const std::string& field) {
    try {
      Learner learner(Grid(), Network(), config, 7);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  for (const int threads : {0, kMaxComputeThreads + 1}) {
    LearnerConfig config;
    config.compute_threads = threads;
    expect_refused(config, "compute_threads");
  }
  for (const int pieces : {-1, kMaxShards + 1}) {
    LearnerConfig config;
    config.update_pieces = pieces;
    expect_refused(config, "update_pieces");
  }
}

}  // namespace
}  // namespace rilo::learner
