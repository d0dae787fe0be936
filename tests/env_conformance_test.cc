// One conformance suite for every environment and move style: random rollouts must keep the
// Environment contract, every move's reward must follow the world's own distances, and the
// same seed must give the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "env/doom/doom_world.h"
#include "env/grid_world.h"
#include "env/planner.h"

namespace rilo::env {
namespace {

struct Case {
  GridKind kind;
  MoveStyle moves;
  RewardKind reward;
};

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  std::string name = std::string(GridKindName(info.param.kind)) + "_" +
                     std::string(MoveStyleName(info.param.moves)) + "_" +
                     std::string(RewardKindName(info.param.reward));
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

class EnvConformanceTest : public ::testing::TestWithParam<Case> {
 protected:
  GridConfig Config() const {
    GridConfig c;
    c.kind = GetParam().kind;
    c.moves = GetParam().moves;
    c.reward = GetParam().reward;
    return c;
  }
};

// Steps `steps` random actions (resetting after each episode) and returns every observation
// byte, reward and outcome in order.
std::string Rollout(Environment& env, uint64_t seed, int steps) {
  env.Seed(seed);
  Rng rng(seed + 1);
  const ObservationSpec spec = env.observation_spec();
  std::vector<float> map(spec.map_floats());
  std::vector<float> features(static_cast<size_t>(spec.num_features));
  std::string trace;
  env.Reset();
  for (int i = 0; i < steps; ++i) {
    env.WriteObservation(map.data(), features.data());
    trace.append(reinterpret_cast<const char*>(map.data()), map.size() * sizeof(float));
    trace.append(reinterpret_cast<const char*>(features.data()), features.size() * sizeof(float));
    const StepResult r =
        env.Step(static_cast<int>(rng.Uniform(static_cast<uint32_t>(env.num_actions()))));
    trace.append(reinterpret_cast<const char*>(&r.reward), sizeof r.reward);
    trace.push_back(static_cast<char>(r.outcome));
    if (r.done()) env.Reset();
  }
  return trace;
}

TEST_P(EnvConformanceTest, RandomRolloutsKeepTheContract) {
  GridWorld world(Config(), 123);
  const ObservationSpec spec = world.observation_spec();
  EXPECT_EQ(spec.channels, 1);
  EXPECT_EQ(spec.num_features, 2);
  EXPECT_EQ(world.num_actions(), NumActions(GetParam().moves));
  std::vector<float> map(spec.map_floats());
  float features[2];
  Rng rng(9);
  int episodes = 0;
  int goals = 0;
  const MoveRules rules = MoveRulesOf(world.config());
  while (episodes < 2000) {
    world.Reset();
    // The planner's view of which moves are carried out, under the world's own rules.
    const Ways ways = WaysOf(world.map(), rules);
    ++episodes;
    ASSERT_EQ(world.steps(), 0);
    ASSERT_FALSE(world.done());
    StepResult r;
    do {
      world.WriteObservation(map.data(), features);
      int agents = 0;
      for (float v : map) {
        ASSERT_TRUE(v == kEmptyValue || v == kTrapValue || v == kGoalValue || v == kAgentValue);
        agents += v == kAgentValue;
      }
      ASSERT_EQ(agents, 1);
      for (float f : features) {
        ASSERT_GT(f, 0.0f);
        ASSERT_LT(f, 1.0f);
      }
      ASSERT_FALSE(world.map().IsTrap(world.agent()));
      const int action = static_cast<int>(rng.Uniform(static_cast<uint32_t>(world.num_actions())));
      const bool safe = MoveSafe(world.map(), rules.style, ways, world.agent(), action);
      r = world.Step(action);
      ASSERT_TRUE(std::isfinite(r.reward));
      // A step ends on a trap exactly where the planner says the move is not carried out (the
      // action past the limit is not carried out at all: a timeout).
      if (r.outcome != Outcome::kTimeout) {
        ASSERT_EQ(r.outcome == Outcome::kTrap, !safe);
      }
      if (r.outcome == Outcome::kGoal) {
        ASSERT_EQ(r.reward, 1.0f);
        ++goals;
      } else if (r.done()) {
        ASSERT_EQ(r.reward, -1.0f);
      } else if (GetParam().reward == RewardKind::kSparse) {
        ASSERT_EQ(r.reward, 0.0f);
      } else {
        ASSERT_LE(std::fabs(r.reward), 0.01f + 0.1f * 20);
      }
      ASSERT_LE(world.steps(), world.max_actions() + 1);
    } while (!r.done());
    ASSERT_TRUE(world.done());
    if (r.outcome == Outcome::kTimeout) {
      ASSERT_EQ(world.steps(), world.max_actions() + 1);
    }
  }
  // A random walker reaches the goal now and then on grid-f (on grid-p the goal is rooms away).
  if (GetParam().kind == GridKind::kFull) {
    EXPECT_GT(goals, 0);
  }
}

// The world's own transitions, found by putting the agent on every free cell and taking every
// action there, give the distances to the goal by a plain breadth-first search. Against them,
// cell by cell: the map is solvable within the action limit from its start, and the dense
// reward of each move that goes on is -step_cost + scale * (min(d, cap) - min(d', cap)) (the
// sparse one 0). The reference uses nothing of the planner.
TEST_P(EnvConformanceTest, RewardsFollowTheWorldsOwnDistancesCellByCell) {
  GridWorld generated(Config(), 321);
  GridWorld world(Config());
  const DenseRewardParams& p = world.config().dense;
  const int episodes = 300;
  int64_t checked = 0;
  for (int e = 0; e < episodes; ++e) {
    generated.Reset();
    const GridMap map = generated.map();
    const int cells = map.width * map.height;
    // to[c * 16 + a]: where action a from cell c lands, -1 where the episode ends there.
    std::vector<int> to(static_cast<size_t>(cells) * 16, -1);
    std::vector<float> reward(to.size(), 0.0f);
    for (int c = 0; c < cells; ++c) {
      if (map.IsTrap(c) || c == map.goal) continue;
      for (int a = 0; a < world.num_actions(); ++a) {
        GridMap from = map;
        from.start = c;
        world.ResetTo(from);
        const StepResult r = world.Step(a);
        const size_t at = static_cast<size_t>(c) * 16 + static_cast<size_t>(a);
        reward[at] = r.reward;
        if (r.outcome == Outcome::kRunning || r.outcome == Outcome::kGoal) to[at] = world.agent();
      }
    }
    // Breadth-first from the goal over the moves that reach a cell.
    std::vector<int> d(static_cast<size_t>(cells), -1);
    d[static_cast<size_t>(map.goal)] = 0;
    for (int level = 0, changed = 1; changed; ++level) {
      changed = 0;
      for (int c = 0; c < cells; ++c) {
        if (d[static_cast<size_t>(c)] != -1) continue;
        for (int a = 0; a < world.num_actions(); ++a) {
          const int next = to[static_cast<size_t>(c) * 16 + static_cast<size_t>(a)];
          if (next >= 0 && d[static_cast<size_t>(next)] == level) {
            d[static_cast<size_t>(c)] = level + 1;
            changed = 1;
            break;
          }
        }
      }
    }
    const int from_start = d[static_cast<size_t>(map.start)];
    ASSERT_NE(from_start, -1) << "episode " << e << ": the goal cannot be reached";
    ASSERT_LE(from_start, world.max_actions()) << "episode " << e;
    const auto shaped = [&](int c) {
      const int v = d[static_cast<size_t>(c)];
      return static_cast<float>(v == -1 ? p.distance_cap : std::min(v, p.distance_cap));
    };
    for (int c = 0; c < cells; ++c) {
      for (int a = 0; a < world.num_actions(); ++a) {
        const size_t at = static_cast<size_t>(c) * 16 + static_cast<size_t>(a);
        const int next = to[at];
        if (next < 0 || next == map.goal) continue;
        const float want = GetParam().reward == RewardKind::kSparse
                               ? 0.0f
                               : -p.step_cost + p.distance_scale * (shaped(c) - shaped(next));
        ASSERT_NEAR(reward[at], want, 1e-6f)
            << "episode " << e << ", cell " << c << ", action " << a << " to " << next;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, episodes * 20);
}

TEST_P(EnvConformanceTest, SameSeedGivesIdenticalBytesOtherSeedsDiffer) {
  GridWorld a(Config());
  GridWorld b(Config());
  const std::string first = Rollout(a, 77, 3000);
  EXPECT_EQ(first, Rollout(b, 77, 3000));
  EXPECT_EQ(first, Rollout(a, 77, 3000));  // reseeding restarts the stream
  EXPECT_NE(first, Rollout(b, 78, 3000));
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    for (MoveStyle moves :
         {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight, MoveStyle::kSixteenWay}) {
      for (RewardKind reward : {RewardKind::kSparse, RewardKind::kDense}) {
        cases.push_back({kind, moves, reward});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllGridWorlds, EnvConformanceTest, ::testing::ValuesIn(AllCases()),
                         CaseName);

// doom-myway under every action space, spawn rule and reward.
struct DoomCase {
  doom::ActionSpace actions;
  doom::SpawnRule spawn;
  RewardKind reward;
};

std::string DoomCaseName(const ::testing::TestParamInfo<DoomCase>& info) {
  std::string name = std::string(doom::ActionSpaceName(info.param.actions)) + "_" +
                     std::string(doom::SpawnRuleName(info.param.spawn)) + "_" +
                     std::string(RewardKindName(info.param.reward));
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

class DoomConformanceTest : public ::testing::TestWithParam<DoomCase> {
 protected:
  doom::DoomConfig Config() const {
    doom::DoomConfig c;
    c.actions = GetParam().actions;
    c.spawn = GetParam().spawn;
    c.reward = GetParam().reward;
    c.frame_stack = 2;
    return c;
  }
};

// Random episodes keep the contract: observations in [0, 1], rewards finite and of the
// reward's kind, +1 only at the vest (which the player then touches), episodes that end by
// the vest or at exactly timeout_tics, never more actions than max_actions(), and the player
// where it fits.
TEST_P(DoomConformanceTest, RandomRolloutsKeepTheContract) {
  doom::DoomWorld world(Config(), 123);
  const ObservationSpec spec = world.observation_spec();
  EXPECT_EQ(spec.channels, 6);
  EXPECT_EQ(spec.num_features, 0);
  EXPECT_EQ(world.num_actions(), static_cast<int>(doom::ActionButtons(GetParam().actions).size()));
  std::vector<float> map(spec.map_floats());
  Rng rng(9);
  for (int episode = 0; episode < 3; ++episode) {
    world.Reset();
    ASSERT_EQ(world.steps(), 0);
    ASSERT_EQ(world.tics(), 0);
    StepResult r;
    do {
      world.WriteObservation(map.data(), nullptr);
      for (float v : map) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
      r = world.Step(static_cast<int>(rng.Uniform(static_cast<uint32_t>(world.num_actions()))));
      ASSERT_TRUE(std::isfinite(r.reward));
      ASSERT_FALSE(world.level().BoxHitsWall(world.player().position));
      const bool at_vest = world.level().TouchesVest(world.player().position);
      ASSERT_EQ(r.outcome == Outcome::kGoal, at_vest);
      if (GetParam().reward == RewardKind::kSparse) {
        ASSERT_EQ(r.reward, at_vest ? 1.0f : 0.0f);
      } else {
        // Shaping is at most a step's walk (4 tics of at most 8.4 units) over the scale.
        ASSERT_LE(std::fabs(r.reward - (at_vest ? 1.0f : 0.0f)),
                  4 * 8.4 / world.config().dense_scale + 1e-6);
      }
      ASSERT_LE(world.steps(), world.max_actions());
    } while (!r.done());
    if (r.outcome == Outcome::kTimeout) {
      ASSERT_EQ(world.tics(), world.config().timeout_tics);
    }
  }
}

TEST_P(DoomConformanceTest, SameSeedGivesIdenticalBytesOtherSeedsDiffer) {
  doom::DoomWorld a(Config());
  doom::DoomWorld b(Config());
  // 600 steps: at least one whole episode (a random walk times out at 525) and the next
  // one's spawn draw.
  const std::string first = Rollout(a, 77, 600);
  EXPECT_EQ(first, Rollout(b, 77, 600));
  EXPECT_EQ(first, Rollout(a, 77, 600));
  EXPECT_NE(first, Rollout(b, 78, 600));
}

std::vector<DoomCase> AllDoomCases() {
  std::vector<DoomCase> cases;
  for (doom::ActionSpace actions :
       {doom::ActionSpace::kSingle, doom::ActionSpace::kMulti, doom::ActionSpace::kRight}) {
    for (doom::SpawnRule spawn :
         {doom::SpawnRule::kDense, doom::SpawnRule::kSparse, doom::SpawnRule::kVerySparse}) {
      for (RewardKind reward : {RewardKind::kSparse, RewardKind::kDense}) {
        cases.push_back({actions, spawn, reward});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(DoomMyway, DoomConformanceTest, ::testing::ValuesIn(AllDoomCases()),
                         DoomCaseName);

}  // namespace
}  // namespace rilo::env
