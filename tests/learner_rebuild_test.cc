// The learner rebuilds every state an actor acted in from the logged states (grids' layout
// and positions, doom-myway's poses, drawn again), and runs the policy over each episode from
// a zero LSTM state. Where both hold the same
// weights, the learner's probability of each logged action must be the actor's: for every
// env and move style, through both heads, with episodes restarting in the actor's env slots
// (the LSTM state of a slot is zeroed at each new episode) and each slot at its own step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "actor/actor.h"
#include "learner/learner.h"
#include "model/compute_threads.h"

namespace rilo {
namespace {

struct RebuildCase {
  env::GridKind kind;
  env::MoveStyle moves;
};

std::string CaseName(const ::testing::TestParamInfo<RebuildCase>& info) {
  std::string name = std::string(env::GridKindName(info.param.kind)) + "_" +
                     std::string(env::MoveStyleName(info.param.moves));
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

class LearnerRebuildTest : public ::testing::TestWithParam<RebuildCase> {};

// Episodes of a fresh actor holding the learner's current weights.
std::vector<TrajectoryMessage> Play(const env::EnvConfig& grid,
                                    const model::PolicyNetworkConfig& network,
                                    learner::Learner& learner, uint64_t seed) {
  actor::ActorConfig config;
  config.env = grid;
  config.num_envs = 8;
  config.seed = seed;
  actor::Actor actor(config, network);
  PolicyUpdate update;
  learner.MakePolicyUpdate(&update);
  EXPECT_TRUE(actor.ApplyUpdate(update));
  std::vector<TrajectoryMessage> finished;
  while (finished.size() < 64) actor.Step(&finished);
  return finished;
}

// A 9x9 dense-reward grid of `kind` and `moves`.
env::GridConfig SmallGrid(env::GridKind kind, env::MoveStyle moves) {
  env::GridConfig grid;
  grid.kind = kind;
  grid.moves = moves;
  grid.size = 9;
  grid.reward = env::RewardKind::kDense;
  return env::ValidateGridConfig(grid);
}

// A small policy for `grid` with the paper's head, as the train config picks it: LSTM on
// grid-p, feed-forward on grid-f.
model::PolicyNetworkConfig SmallNetwork(const env::GridConfig& grid) {
  model::PolicyNetworkConfig sizes;
  sizes.channels = 4;
  sizes.norm_groups = 2;
  sizes.hidden = 16;
  sizes.head =
      grid.kind == env::GridKind::kPartial ? model::HeadKind::kLstm : model::HeadKind::kFeedForward;
  return actor::NetworkConfigFor(grid, sizes);
}

TEST_P(LearnerRebuildTest, TheLearnersLogProbabilitiesAreTheActors) {
  model::UseOneComputeThread();
  const env::GridConfig grid = SmallGrid(GetParam().kind, GetParam().moves);
  const model::PolicyNetworkConfig network = SmallNetwork(grid);
  learner::LearnerConfig config;
  config.learning_rate = 0.05;  // a few large steps move the policy far from uniform
  config.grad_clip = 100.0;
  learner::Learner learner(grid, network, config, 3);

  int64_t states = 0;
  int64_t longest = 0;
  double spread = 0;  // how far the policy is from uniform: the check's power
  for (int round = 0; round < 4; ++round) {
    const std::vector<TrajectoryMessage> batch = Play(grid, network, learner, 10 + round);
    const double uniform = -std::log(static_cast<double>(env::NumActions(grid.moves)));
    for (const TrajectoryMessage& m : batch) {
      longest = std::max<int64_t>(longest, m.trajectory().actions_size());
      for (const float lp : m.behaviour_log_probs()) spread = std::max(spread, lp - uniform);
    }
    const learner::UpdateMetrics metrics = learner.Update(batch);
    states += metrics.states;
    // Float rounding of the batched step against the [T, B] sequence only.
    EXPECT_LT(metrics.max_abs_log_ratio, 2e-5) << "round " << round;
  }
  EXPECT_GT(states, 256);
  // Episodes long enough for the LSTM state to matter, and a policy peaked enough that a
  // state or an observation the actor did not see would move its log-probabilities.
  EXPECT_GE(longest, 5);
  EXPECT_GT(spread, 0.3);
}

// An unrolled update (windows of 3 actions, learner/learner.h unroll_length) carries each
// episode's LSTM state from window to window: the learner's log-probabilities in every window
// are still the actor's. A learning rate of 1e-9 keeps the weights between windows where the
// actor had them; they come from a learner that first made the policy peaked.
TEST(LearnerRebuildUnrollTest, WindowsCarryTheActorsLstmState) {
  model::UseOneComputeThread();
  const env::GridConfig grid = SmallGrid(env::GridKind::kPartial, env::MoveStyle::kFourWay);
  const model::PolicyNetworkConfig network = SmallNetwork(grid);
  ASSERT_EQ(network.head, model::HeadKind::kLstm);
  learner::LearnerConfig config;
  config.learning_rate = 0.05;
  config.grad_clip = 100.0;
  learner::Learner peaked(grid, network, config, 3);
  for (int round = 0; round < 3; ++round) peaked.Update(Play(grid, network, peaked, 10 + round));
  config.learning_rate = 1e-9;
  config.unroll_length = 3;
  learner::Learner unrolled(grid, network, config, 3);
  unrolled.LoadCheckpoint(peaked.SaveCheckpoint({}));
  const std::vector<TrajectoryMessage> batch = Play(grid, network, unrolled, 20);
  int64_t longest = 0;
  double spread = 0;
  const double uniform = -std::log(static_cast<double>(env::NumActions(grid.moves)));
  for (const TrajectoryMessage& m : batch) {
    longest = std::max<int64_t>(longest, m.trajectory().actions_size());
    for (const float lp : m.behaviour_log_probs()) spread = std::max(spread, lp - uniform);
  }
  const learner::UpdateMetrics metrics = unrolled.Update(batch);
  EXPECT_EQ(metrics.optimizer_steps, (longest + 2) / 3);
  EXPECT_GE(metrics.optimizer_steps, 3);
  EXPECT_LT(metrics.max_abs_log_ratio, 2e-5);
  EXPECT_GT(spread, 0.3);
}

std::vector<RebuildCase> AllCases() {
  std::vector<RebuildCase> cases;
  for (env::GridKind kind : {env::GridKind::kFull, env::GridKind::kPartial}) {
    for (env::MoveStyle moves : {env::MoveStyle::kFourWay, env::MoveStyle::kKing,
                                 env::MoveStyle::kKnight, env::MoveStyle::kSixteenWay}) {
      cases.push_back({kind, moves});
    }
  }
  return cases;
}

// doom-myway's frames through the pixel encoder and its LSTM, for every action space, with
// a frame stack: small frames and short episodes keep it quick.
TEST(LearnerRebuildDoomTest, TheLearnersLogProbabilitiesAreTheActors) {
  model::UseOneComputeThread();
  for (const env::doom::ActionSpace space :
       {env::doom::ActionSpace::kSingle, env::doom::ActionSpace::kMulti,
        env::doom::ActionSpace::kRight}) {
    env::doom::DoomConfig doom;
    doom.actions = space;
    doom.spawn = env::doom::SpawnRule::kDense;
    doom.reward = env::RewardKind::kDense;
    doom.timeout_tics = 80;  // 20 actions
    doom.frame_width = 16;
    doom.frame_height = 12;
    doom.frame_stack = 2;
    model::PolicyNetworkConfig sizes;
    sizes.conv_layers = 2;
    sizes.channels = 4;
    sizes.hidden = 16;
    sizes.head = model::HeadKind::kLstm;
    const model::PolicyNetworkConfig network = actor::NetworkConfigFor(doom, sizes);
    ASSERT_EQ(network.encoder, model::Encoder::kPixels);
    ASSERT_EQ(network.in_channels, 6);
    learner::LearnerConfig config;
    config.learning_rate = 0.05;
    config.grad_clip = 100.0;
    learner::Learner learner(doom, network, config, 3);
    double spread = 0;
    for (int round = 0; round < 3; ++round) {
      const std::vector<TrajectoryMessage> batch = Play(doom, network, learner, 20 + round);
      const double uniform = -std::log(static_cast<double>(network.num_actions));
      for (const TrajectoryMessage& m : batch) {
        ASSERT_EQ(m.trajectory().poses_size(), 3 * (m.trajectory().actions_size() + 1));
        for (const float lp : m.behaviour_log_probs()) spread = std::max(spread, lp - uniform);
      }
      const learner::UpdateMetrics metrics = learner.Update(batch);
      EXPECT_LT(metrics.max_abs_log_ratio, 2e-5)
          << env::doom::ActionSpaceName(space) << " round " << round;
    }
    EXPECT_GT(spread, 0.1) << env::doom::ActionSpaceName(space);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryEnvAndMoveStyle, LearnerRebuildTest, ::testing::ValuesIn(AllCases()),
                         CaseName);

}  // namespace
}  // namespace rilo
