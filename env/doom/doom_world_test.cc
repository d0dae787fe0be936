#include "env/doom/doom_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "env/doom/geodesic_agent.h"

namespace rilo::env::doom {
namespace {

TEST(DoomWorldTest, ActionSpacesAreThePapers) {
  const auto single = ActionButtons(ActionSpace::kSingle);
  const auto multi = ActionButtons(ActionSpace::kMulti);
  const auto right = ActionButtons(ActionSpace::kRight);
  ASSERT_EQ(single.size(), 4u);
  ASSERT_EQ(multi.size(), 8u);
  ASSERT_EQ(right.size(), 4u);
  for (const Buttons& b : single) EXPECT_LE(b.forward + b.turn_left + b.turn_right, 1);
  std::set<std::string> names;
  for (const Buttons& b : multi) names.insert(ButtonsName(b));
  EXPECT_EQ(names.size(), 8u);  // every set of the three buttons, once
  for (const Buttons& b : right) {
    EXPECT_FALSE(b.turn_left);
    EXPECT_TRUE(names.count(ButtonsName(b)));
  }
  EXPECT_EQ(ButtonsName(multi[5]), "forward+turn-right");
  EXPECT_EQ(ButtonsName(single[0]), "no-op");
  EXPECT_EQ(ParseActionSpace("right"), ActionSpace::kRight);
  EXPECT_THROW(ParseActionSpace("left"), InputError);
  EXPECT_EQ(ParseSpawnRule("very-sparse"), SpawnRule::kVerySparse);
  EXPECT_THROW(ParseSpawnRule("far"), InputError);
}

TEST(DoomWorldTest, SpawnsFollowTheirRules) {
  DoomConfig config;
  config.spawn = SpawnRule::kSparse;
  DoomWorld sparse(config, 1);
  config.spawn = SpawnRule::kVerySparse;
  DoomWorld very(config, 1);
  config.spawn = SpawnRule::kDense;
  DoomWorld dense(config, 1);
  std::set<int> sectors;
  int facing_quadrants[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    sparse.Reset();
    EXPECT_EQ(sparse.player().position, Eigen::Vector2d(240, -176));
    EXPECT_GE(sparse.player().angle, 0.0);
    EXPECT_LT(sparse.player().angle, 3.6);
    very.Reset();
    EXPECT_EQ(very.player().position, MyWayHome().SpawnOf(15).position);
    EXPECT_GE(very.player().angle, 176.4);
    EXPECT_LT(very.player().angle, 180.0 + 3.6);
    dense.Reset();
    sectors.insert(MyWayHome().SectorAt(dense.player().position) * 100 +
                   static_cast<int>(dense.player().position.x()));
    ++facing_quadrants[static_cast<int>(dense.player().angle / 90.0)];
  }
  EXPECT_EQ(sectors.size(), 17u);  // every spot
  for (int q : facing_quadrants) EXPECT_GT(q, 400);
}

TEST(DoomWorldTest, TimesOutAt2100Tics) {
  DoomWorld world(DoomConfig{}, 2);
  EXPECT_EQ(world.max_actions(), 525);
  world.Reset();
  StepResult r;
  int steps = 0;
  while (!r.done()) {
    r = world.Step(0);  // no-op
    ++steps;
  }
  EXPECT_EQ(r.outcome, Outcome::kTimeout);
  EXPECT_EQ(r.reward, 0.0f);
  EXPECT_EQ(steps, 525);
  EXPECT_EQ(world.tics(), 2100);
  DoomConfig odd;
  odd.action_repeat = 7;
  odd.timeout_tics = 100;
  DoomWorld seven(odd, 2);
  EXPECT_EQ(seven.max_actions(), 15);  // 14 whole actions and one cut short at tic 100
  seven.Reset();
  for (int i = 0; i < 14; ++i) ASSERT_FALSE(seven.Step(1).done());
  EXPECT_EQ(seven.Step(1).outcome, Outcome::kTimeout);
  EXPECT_EQ(seven.tics(), 100);
}

// The facts: about 253 tics (63 agent steps) along the shortest path from the sparse spawn,
// which faces east, the path's first heading. The geodesic agent turns on the spot at each
// corner with `single`, so it is slower than the facts' estimate, and walks a little further
// than the shortest path (1283 to the vest's centre, 36 less to the pickup box). With `multi`
// it turns while walking; with `right` every left turn is a right turn of 270 to 360 degrees.
TEST(DoomWorldTest, TheGeodesicAgentReachesTheVestInEveryActionSpace) {
  struct Expected {
    ActionSpace actions;
    int max_tics;
  };
  for (const Expected& e :
       {Expected{ActionSpace::kSingle, 253 * 3 / 2}, Expected{ActionSpace::kMulti, 253 * 3 / 2},
        Expected{ActionSpace::kRight, 253 * 4}}) {
    DoomConfig config;
    config.actions = e.actions;
    DoomWorld world(config, 5);
    world.Reset();
    StepResult r;
    double walked = 0.0;
    while (!r.done()) {
      const Eigen::Vector2d before = world.player().position;
      r = world.Step(GeodesicAction(world));
      walked += (world.player().position - before).norm();
    }
    const std::string space(ActionSpaceName(e.actions));
    EXPECT_EQ(r.outcome, Outcome::kGoal) << space;
    EXPECT_EQ(r.reward, 1.0f) << space;
    RecordProperty(space + "_tics", world.tics());
    RecordProperty(space + "_walked", static_cast<int>(walked));
    EXPECT_GE(world.tics(), 253 * 9 / 10) << space;
    EXPECT_LE(world.tics(), e.max_tics) << space;
    EXPECT_GE(walked, 1283 - 36 - 30) << space;
    EXPECT_LE(walked, 1283 * 1.15) << space;
  }
}

TEST(DoomWorldTest, DenseShapingSumsToTheDistanceWalked) {
  DoomConfig config;
  config.reward = RewardKind::kDense;
  config.spawn = SpawnRule::kDense;
  DoomWorld world(config, 8);
  Rng rng(4);
  for (int episode = 0; episode < 5; ++episode) {
    world.Reset();
    const double start = world.distances().At(world.player().position);
    double sum = 0.0;
    StepResult r;
    while (!r.done()) {
      r = world.Step(static_cast<int>(rng.Uniform(4)));
      sum += r.reward;
    }
    const double end = world.distances().At(world.player().position);
    const double goal = r.outcome == Outcome::kGoal ? 1.0 : 0.0;
    EXPECT_NEAR(sum, goal + (start - end) / config.dense_scale, 1e-3);
  }
}

TEST(DoomWorldTest, ObservationsAreTheRenderedFramesOldestFirst) {
  DoomConfig config;
  config.frame_stack = 3;
  DoomWorld rgb(config, 3);
  config.grey = true;
  DoomWorld grey(config, 3);
  const ObservationSpec spec = rgb.observation_spec();
  EXPECT_EQ(spec.channels, 9);
  EXPECT_EQ(spec.height, 42);
  EXPECT_EQ(spec.width, 42);
  EXPECT_EQ(spec.num_features, 0);
  EXPECT_EQ(grey.observation_spec().channels, 3);
  const size_t plane = 42 * 42;
  std::vector<float> a(spec.map_floats());
  std::vector<float> g(grey.observation_spec().map_floats());
  rgb.Reset();
  grey.Reset();
  rgb.WriteObservation(a.data(), nullptr);
  // At reset every frame is the first one.
  for (size_t i = 0; i < 3 * plane; ++i) ASSERT_EQ(a[i], a[i + 3 * plane]);
  std::vector<float> first(a.begin() + 6 * plane, a.end());
  rgb.Step(2);  // turn left: a new picture
  grey.Step(2);
  rgb.WriteObservation(a.data(), nullptr);
  grey.WriteObservation(g.data(), nullptr);
  EXPECT_EQ(std::vector<float>(a.begin() + 3 * plane, a.begin() + 6 * plane), first);
  EXPECT_NE(std::vector<float>(a.begin() + 6 * plane, a.end()), first);
  for (size_t p = 0; p < plane; ++p) {
    ASSERT_GE(a[p], 0.0f);
    ASSERT_LE(a[p], 1.0f);
    const float luma =
        0.299f * a[6 * plane + p] + 0.587f * a[7 * plane + p] + 0.114f * a[8 * plane + p];
    ASSERT_NEAR(g[2 * plane + p], luma, 1e-5f);
  }
}

TEST(DoomWorldTest, ResetToPlacesThePlayerOrSaysWhyNot) {
  DoomWorld world(DoomConfig{}, 1);
  world.ResetTo({{1040, -300}, -90.0});
  EXPECT_EQ(world.player().angle, 270.0);
  EXPECT_FALSE(world.done());
  StepResult r;
  while (!r.done()) r = world.Step(1);
  EXPECT_EQ(r.outcome, Outcome::kGoal);
  EXPECT_LT(world.tics(), 20);
  EXPECT_THROW(world.ResetTo({{161, -176}, 0.0}), InputError);  // inside a wall's reach
  EXPECT_THROW(world.ResetTo({{0, 0}, 0.0}), InputError);       // outside the level
}

TEST(DoomWorldTest, BadSettingsAreNamed) {
  const auto message = [](DoomConfig c) {
    try {
      DoomWorld world(c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  DoomConfig c;
  c.action_repeat = 0;
  EXPECT_EQ(message(c), "doom config: action_repeat = 0 is invalid; accepted: 1 to 35");
  c = DoomConfig{};
  c.frame_stack = 9;
  EXPECT_EQ(message(c), "doom config: frame_stack = 9 is invalid; accepted: 1 to 8");
  c = DoomConfig{};
  c.frame_width = 2000;
  EXPECT_EQ(message(c), "doom config: frame_width = 2000 is invalid; accepted: 8 to 1024");
  c = DoomConfig{};
  c.dense_scale = std::nan("");
  EXPECT_NE(message(c).find("dense_scale"), std::string::npos);
}

}  // namespace
}  // namespace rilo::env::doom
