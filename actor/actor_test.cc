#include "actor/actor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <torch/torch.h>

#include "actor/episode_quota.h"
#include "actor/evaluated_paths.h"
#include "actor/evaluation.h"
#include "common/error.h"
#include "model/policy_network.h"
#include "model/weights.h"

namespace rilo::actor {
namespace {

env::GridConfig OpenGrid() {
  env::GridConfig g;
  g.size = 9;
  g.trap_probability = 0.0;
  return env::ValidateGridConfig(g);
}

model::PolicyNetworkConfig Network(const env::GridConfig& grid) {
  model::PolicyNetworkConfig sizes;
  sizes.channels = 4;
  sizes.norm_groups = 2;
  sizes.hidden = 8;
  return NetworkConfigFor(grid, sizes);
}

// Weights whose policy depends on the tau input only: with tau = 1 action 0 has a logit 30
// above the others, with tau = 0 all logits are equal.
PolicyUpdate TauOnlyPolicy(const model::PolicyNetworkConfig& config, int64_t version, float v) {
  model::PolicyNetwork net(config);
  torch::NoGradGuard no_grad;
  for (auto& p : net->named_parameters()) p.value().zero_();
  auto params = net->named_parameters();
  // The encoding ends with the features (x, y, tau): tau is its last column.
  params["hidden.weight"][0][net->encoding_size() - 1] = 1.0f;
  params["policy.weight"][0][0] = 30.0f;
  PolicyUpdate update;
  model::SaveWeights(*net, &update);
  update.set_version(version);
  update.set_success_rate(v);
  return update;
}

// Plays until `episodes` have finished.
std::vector<TrajectoryMessage> Play(Actor& actor, size_t episodes) {
  std::vector<TrajectoryMessage> finished;
  while (finished.size() < episodes) actor.Step(&finished);
  return finished;
}

TEST(ActorTest, TauFollowsBernoulliOfOneMinusV) {
  const env::GridConfig grid = OpenGrid();
  for (const float v : {0.0f, 0.3f, 0.8f}) {
    ActorConfig config;
    config.env = grid;
    config.num_envs = 16;
    config.self_explore = true;
    config.seed = 3;
    Actor actor(config, Network(grid));
    ASSERT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 1, v)));
    EXPECT_FLOAT_EQ(actor.success_rate(), v);
    const std::vector<TrajectoryMessage> episodes = Play(actor, 4000);
    int64_t taus = 0;
    for (const TrajectoryMessage& m : episodes) taus += m.trajectory().tau();
    const double rate = static_cast<double>(taus) / static_cast<double>(episodes.size());
    // Binomial standard deviation at n = 4000 is at most 0.008.
    EXPECT_NEAR(rate, 1.0 - v, 0.03) << "v " << v;
  }
}

TEST(ActorTest, WithoutSelfExplorationTauIsAlwaysOne) {
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 8;
  Actor actor(config, Network(grid));
  ASSERT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 1, 0.9f)));
  for (const TrajectoryMessage& m : Play(actor, 200)) EXPECT_TRUE(m.trajectory().tau());
}

// Actions taken in episodes with the given tau, and how many of them were action 0.
struct ActionCount {
  int64_t actions = 0;
  int64_t zero = 0;
  double zero_share() const { return static_cast<double>(zero) / static_cast<double>(actions); }
};
ActionCount CountActions(const std::vector<TrajectoryMessage>& episodes, bool tau) {
  ActionCount c;
  for (const TrajectoryMessage& m : episodes) {
    if (m.trajectory().tau() != tau) continue;
    for (int a : m.trajectory().actions()) {
      ++c.actions;
      c.zero += a == 0;
    }
  }
  return c;
}

TEST(ActorTest, AFixedTauOfZeroReachesEveryEpisodeAndThePolicyInput) {
  // Evaluation of a self-exploring policy in its free mode: tau = 0 for every episode, so the
  // tau-only policy spreads over all actions instead of always taking action 0.
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 8;
  config.epsilon = 0.0;
  config.tau = false;
  Actor actor(config, Network(grid));
  ASSERT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 1, 0.0f)));
  const std::vector<TrajectoryMessage> episodes = Play(actor, 200);
  for (const TrajectoryMessage& m : episodes) EXPECT_FALSE(m.trajectory().tau());
  const ActionCount free = CountActions(episodes, false);
  ASSERT_GT(free.actions, 100);
  EXPECT_NEAR(free.zero_share(), 0.25, 0.08);
}

TEST(ActorTest, TheTauBitReachesThePolicyInput) {
  // The policy picks action 0 only when its tau input is 1: episodes with tau = 1 take
  // action 0 throughout, episodes with tau = 0 spread over all actions.
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 16;
  config.epsilon = 0.0;
  config.self_explore = true;
  Actor actor(config, Network(grid));
  ASSERT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 1, 0.5f)));
  const std::vector<TrajectoryMessage> episodes = Play(actor, 400);
  const ActionCount imitating = CountActions(episodes, true);
  const ActionCount free = CountActions(episodes, false);
  ASSERT_GT(imitating.actions, 100);
  ASSERT_GT(free.actions, 100);
  EXPECT_EQ(imitating.zero, imitating.actions);
  EXPECT_NEAR(free.zero_share(), 0.25, 0.08);  // uniform over four actions
}

TEST(ActorTest, NeverGoesBackToAnOlderVersion) {
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 2;
  Actor actor(config, Network(grid));
  EXPECT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 5, 0.1f)));
  EXPECT_FALSE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 4, 0.9f)));
  EXPECT_FALSE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 5, 0.9f)));
  EXPECT_EQ(actor.policy_version(), 5);
  EXPECT_FLOAT_EQ(actor.success_rate(), 0.1f);
}

// A fresh actor holds no learner weights: the learner's (or a snapshot's) version 0 must be
// applied, not taken for the actor's own random initialization.
TEST(ActorTest, AppliesVersionZeroToAFreshActor) {
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 2;
  Actor actor(config, Network(grid));
  EXPECT_EQ(actor.policy_version(), -1);
  EXPECT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 0, 0.0f)));
  EXPECT_EQ(actor.policy_version(), 0);
  // The tau-only policy picks action 0 (up) every time with tau = 1: version 0's weights act.
  config.epsilon = 0.0;
  Actor greedy(config, Network(grid));
  ASSERT_TRUE(greedy.ApplyUpdate(TauOnlyPolicy(Network(grid), 0, 0.0f)));
  for (const TrajectoryMessage& m : Play(greedy, 4)) {
    for (const int a : m.trajectory().actions()) EXPECT_EQ(a, 0);
  }
}

// Episodes that had not acted when new weights arrived are acted by them, and say so: a
// resumed learner at version 40 must not see them as acted by version -1 (and drop them).
TEST(ActorTest, EpisodesNotStartedTakeTheNewVersion) {
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.num_envs = 8;
  config.self_explore = true;
  config.seed = 5;
  Actor actor(config, Network(grid));
  // v = 1 means tau = 0 for every episode drawn after it; the episodes started before the
  // update drew tau with v = 0 (tau = 1) and must draw again.
  ASSERT_TRUE(actor.ApplyUpdate(TauOnlyPolicy(Network(grid), 40, 1.0f)));
  const std::vector<TrajectoryMessage> first = Play(actor, 8);
  for (const TrajectoryMessage& m : first) {
    EXPECT_EQ(m.trajectory().policy_version(), 40);
    EXPECT_FALSE(m.trajectory().tau());
  }
}

// Freshly initialised weights (seeded): a policy that wanders, reaching the goal sometimes.
PolicyUpdate RandomPolicy(const model::PolicyNetworkConfig& config, uint64_t seed) {
  torch::manual_seed(seed);
  model::PolicyNetwork net(config);
  PolicyUpdate update;
  model::SaveWeights(*net, &update);
  update.set_version(0);
  return update;
}

env::GridConfig TrappedGrid(env::MoveStyle moves) {
  env::GridConfig g;
  g.size = 9;
  g.moves = moves;
  return env::ValidateGridConfig(g);
}

// Each environment counts its first episodes, as many as its share; none past it.
TEST(EpisodeQuotaTest, SharesTheWantedEpisodesAmongTheEnvironments) {
  EpisodeQuota quota(10, 4);  // 3, 3, 2, 2
  const int plays[] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 3, 3, 3};
  int taken[4] = {0, 0, 0, 0};
  for (int env : plays) taken[env] += quota.Take(env);
  EXPECT_EQ(taken[0], 3);
  EXPECT_EQ(taken[1], 3);
  EXPECT_EQ(taken[2], 2);
  EXPECT_EQ(taken[3], 2);
  EXPECT_TRUE(quota.done());
  EpisodeQuota few(2, 4);  // the last two environments count nothing
  EXPECT_FALSE(few.Take(3));
  EXPECT_TRUE(few.Take(1));
  EXPECT_FALSE(few.done());
  EXPECT_TRUE(few.Take(0));
  EXPECT_TRUE(few.done());
}

// An evaluation of as many episodes as environments is one round: its success rate must not
// lean towards the episodes that end early. A policy that wanders on grid-f's maps without
// inner traps mostly steps into a border trap within a few actions, and reaches the goal or
// runs out of actions later; counting the first episodes to finish takes a second trap of
// the same environment in place of a later success (before the fix: 3.1% against 6.4%). The
// rate over 40 such rounds must match that of 80 rounds in one run (where the end's bias
// weighs 80 times less), within 3 standard errors of the two (1,280 and 2,560 episodes).
TEST(EvaluationTest, ASuccessRateDoesNotFavourEpisodesThatEndEarly) {
  const env::GridConfig grid = OpenGrid();
  const PolicyUpdate weights = RandomPolicy(Network(grid), 5);
  EvaluationConfig round;
  round.num_envs = 32;
  round.episodes = 32;
  uint64_t successes = 0;
  uint64_t episodes = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    round.seed = seed;
    const EvaluationResult r = Evaluate(grid, Network(grid), weights, round);
    successes += r.successes;
    episodes += r.episodes;
  }
  EvaluationConfig long_run = round;
  long_run.episodes = 32 * 80;
  long_run.seed = 1000;
  const EvaluationResult all = Evaluate(grid, Network(grid), weights, long_run);
  const double p = static_cast<double>(all.successes) / static_cast<double>(all.episodes);
  ASSERT_GT(p, 0.03) << "the wandering policy should reach some goals";
  ASSERT_LT(p, 0.9) << "and run out of actions in some episodes";
  const double rounds = static_cast<double>(successes) / static_cast<double>(episodes);
  const double se =
      std::sqrt(p * (1 - p) *
                (1.0 / static_cast<double>(episodes) + 1.0 / static_cast<double>(all.episodes)));
  EXPECT_NEAR(rounds, p, 3 * se) << "one-round rate " << rounds << ", long run " << p;
}

// Given maps are played once each, in their order, whatever the slot count (here fewer slots
// than maps, so slots replay maps from the start of the list, and those plays are not counted).
TEST(EvaluationTest, GivenMapsArePlayedOnceEachInTheirOrder) {
  const env::GridConfig grid = TrappedGrid(env::MoveStyle::kFourWay);
  EvaluationConfig own;
  own.episodes = 100;
  own.num_envs = 8;
  own.seed = 7;
  std::vector<EvaluatedEpisode> drawn;
  const EvaluationResult first =
      Evaluate(grid, Network(grid), RandomPolicy(Network(grid), 1), own, {}, &drawn);
  ASSERT_EQ(drawn.size(), 100u);
  EXPECT_EQ(first.episodes, 100u);
  auto maps = std::make_shared<std::vector<env::GridMap>>();
  for (const EvaluatedEpisode& e : drawn) maps->push_back(e.map);

  const env::GridConfig king = TrappedGrid(env::MoveStyle::kKing);
  EvaluationConfig same;
  same.num_envs = 8;
  same.seed = 99;  // ignored for the maps: they are given
  same.maps = maps;
  std::vector<EvaluatedEpisode> played;
  const EvaluationResult second =
      Evaluate(king, Network(king), RandomPolicy(Network(king), 2), same, {}, &played);
  EXPECT_EQ(second.episodes, 100u);
  ASSERT_EQ(played.size(), 100u);
  uint64_t successes = 0;
  for (size_t i = 0; i < played.size(); ++i) {
    EXPECT_EQ(played[i].map.start, (*maps)[i].start) << i;
    EXPECT_EQ(played[i].map.goal, (*maps)[i].goal) << i;
    EXPECT_TRUE(played[i].map.traps == (*maps)[i].traps) << i;
    successes += played[i].success;
  }
  EXPECT_EQ(successes, second.successes);
}

// A greedy policy played again on its own maps does exactly what it did: same outcome and
// steps on every map, so the comparison finds no difference (it would on other maps).
TEST(EvaluationTest, AGreedyPolicyOnItsOwnMapsMatchesItselfEpisodeByEpisode) {
  const env::GridConfig grid = OpenGrid();
  const PolicyUpdate weights = RandomPolicy(Network(grid), 3);
  EvaluationConfig own;
  own.episodes = 200;
  own.greedy = true;
  std::vector<EvaluatedEpisode> a;
  const EvaluationResult ra = Evaluate(grid, Network(grid), weights, own, {}, &a);
  ASSERT_GE(ra.successes, 5u) << "the wandering policy should reach some goals on open maps";
  auto maps = std::make_shared<std::vector<env::GridMap>>();
  for (const EvaluatedEpisode& e : a) maps->push_back(e.map);
  EvaluationConfig same = own;
  same.maps = maps;
  same.num_envs = 5;
  std::vector<EvaluatedEpisode> b;
  Evaluate(grid, Network(grid), weights, same, {}, &b);
  ASSERT_EQ(b.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].success, b[i].success) << i;
    EXPECT_EQ(a[i].steps, b[i].steps) << i;
  }
  const SameMapsComparison c = CompareOnSameMaps(a, b);
  EXPECT_EQ(c.maps, 200u);
  EXPECT_EQ(c.both_solved, ra.successes);
  EXPECT_EQ(c.only_a, 0u);
  EXPECT_EQ(c.only_b, 0u);
  EXPECT_DOUBLE_EQ(c.a_mean_steps, c.b_mean_steps);
  EXPECT_DOUBLE_EQ(c.a_mean_steps, ra.mean_steps_on_success);

  // Episodes of other maps are refused, not compared.
  std::vector<EvaluatedEpisode> other = b;
  other[3].map.goal = other[3].map.goal == 10 ? 11 : 10;
  EXPECT_THROW(CompareOnSameMaps(a, other), InputError);
  other.pop_back();
  EXPECT_THROW(CompareOnSameMaps(a, other), InputError);
}

// The paths table keeps every map and path; read back, its maps replay exactly.
TEST(EvaluatedPathsTest, TheTableRoundTripsMapsAndRefusesDamage) {
  const env::GridConfig grid = TrappedGrid(env::MoveStyle::kKnight);
  EvaluationConfig own;
  own.episodes = 30;
  own.greedy = true;
  std::vector<EvaluatedEpisode> played;
  Evaluate(grid, Network(grid), RandomPolicy(Network(grid), 4), own, {}, &played);
  const std::string table = FormatPaths("runs/a", played) + FormatPaths("runs/b", {played[0]});
  const std::string path = testing::TempDir() + "/paths.tsv";
  const auto write = [&](const std::string& text) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    ASSERT_NE(out, nullptr);
    std::fputs(text.c_str(), out);
    std::fclose(out);
  };
  write("# a comment\n" + table);
  const std::vector<env::GridMap> maps = ReadPathsMaps(path);
  ASSERT_EQ(maps.size(), 30u);  // the first policy's only
  for (size_t i = 0; i < maps.size(); ++i) {
    EXPECT_EQ(maps[i].start, played[i].map.start);
    EXPECT_EQ(maps[i].goal, played[i].map.goal);
    EXPECT_TRUE(maps[i].traps == played[i].map.traps);
    ASSERT_FALSE(played[i].positions.empty());
    EXPECT_EQ(played[i].positions.front(), played[i].map.start);
    EXPECT_EQ(static_cast<int>(played[i].positions.size()), played[i].steps + 1);
  }
  // The line of the first episode holds its outcome, steps and positions as written.
  const std::string first = table.substr(0, table.find('\n'));
  EXPECT_EQ(first.rfind("runs/a\t0\t" + std::string(env::OutcomeName(played[0].outcome)) + "\t" +
                            std::to_string(played[0].steps) + "\t9\t9\t",
                        0),
            0u)
      << first;

  std::string damaged = table;
  damaged[damaged.find("\t9\t9\t") + 5] = '7';  // a cell code that does not exist
  write(damaged);
  EXPECT_THROW(ReadPathsMaps(path), InputError);
  write("runs/a\t0\tgoal\t3\n");
  EXPECT_THROW(ReadPathsMaps(path), InputError);
  write("# nothing\n");
  EXPECT_THROW(ReadPathsMaps(path), InputError);
  EXPECT_THROW(FormatPaths("a\tb", played), InputError);
}

TEST(EvaluationTest, AnEmptyListOfMapsIsRefused) {
  const env::GridConfig grid = OpenGrid();
  ActorConfig config;
  config.env = grid;
  config.maps = std::make_shared<std::vector<env::GridMap>>();
  EXPECT_THROW(Actor(config, Network(grid)), InputError);
}

}  // namespace
}  // namespace rilo::actor
