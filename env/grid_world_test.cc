#include "env/grid_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "env/test_maps.h"

namespace rilo::env {
namespace {

using testing::BorderedMap;

GridConfig Config(GridKind kind, MoveStyle moves, RewardKind reward = RewardKind::kSparse) {
  GridConfig c;
  c.kind = kind;
  c.moves = moves;
  c.reward = reward;
  return c;
}

int ActionFor(MoveStyle style, int drow, int dcol) {
  const auto moves = Moves(style);
  for (size_t a = 0; a < moves.size(); ++a) {
    if (moves[a] == Move{drow, dcol}) return static_cast<int>(a);
  }
  ADD_FAILURE() << "no move (" << drow << ", " << dcol << ")";
  return 0;
}

struct Observation {
  std::vector<float> map;
  float x;
  float y;
};

Observation Observe(const GridWorld& world) {
  Observation o;
  o.map.resize(world.observation_spec().map_floats());
  float features[2];
  world.WriteObservation(o.map.data(), features);
  o.x = features[0];
  o.y = features[1];
  return o;
}

TEST(GridWorldTest, KnightJumpsOverTrapsOnlyTheLandingCellCounts) {
  GridWorld world(Config(GridKind::kFull, MoveStyle::kKnight));
  GridMap map = BorderedMap(13, 11, 11, 5, 5);
  // Wall the agent in on every adjacent cell: a knight still gets out.
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if (dr != 0 || dc != 0) map.traps.Set(5 + dr, 5 + dc);
    }
  }
  world.ResetTo(map);
  const StepResult r = world.Step(ActionFor(MoveStyle::kKnight, -2, 1));
  EXPECT_EQ(r.outcome, Outcome::kRunning);
  EXPECT_EQ(r.reward, 0.0f);
  EXPECT_EQ(world.agent(), map.Cell(3, 6));

  // A 4-way agent in the same spot dies on any move.
  GridWorld walker(Config(GridKind::kFull, MoveStyle::kFourWay));
  walker.ResetTo(map);
  const StepResult dead = walker.Step(ActionFor(MoveStyle::kFourWay, 0, 1));
  EXPECT_EQ(dead.outcome, Outcome::kTrap);
  EXPECT_EQ(dead.reward, -1.0f);
  EXPECT_TRUE(walker.done());
}

// grid-p under the paper's wall rule: a jump needs a way between that avoids the walls; a
// jump with none steps on a wall and ends the episode. Under over-walls only the landing
// counts, as on grid-f.
TEST(GridWorldTest, GridPWallsStopJumpsUnderThePapersRule) {
  // A grid-p map: the cross of walls on row and column 6 of 13, a passage in the left arm at
  // (6, 2). The knight stands at (5, 2), just above the passage.
  GridMap map = BorderedMap(13, 11, 11, 5, 2);
  for (int i = 1; i < 12; ++i) {
    map.traps.Set(6, i);
    map.traps.Set(i, 6);
  }
  map.traps.Clear(6, 2);
  for (const WallRule rule : {WallRule::kPaper, WallRule::kOverWalls}) {
    GridConfig config = Config(GridKind::kPartial, MoveStyle::kKnight);
    config.wall_rule = rule;
    GridWorld world(config);
    // (2, 1) to (7, 3): the walk down through the passage (6, 2), then right, is free.
    world.ResetTo(map);
    EXPECT_EQ(world.Step(ActionFor(MoveStyle::kKnight, 2, 1)).outcome, Outcome::kRunning);
    EXPECT_EQ(world.agent(), map.Cell(7, 3));
    // (1, 2) to (6, 4) lands on the wall under either rule.
    world.ResetTo(map);
    EXPECT_EQ(world.Step(ActionFor(MoveStyle::kKnight, 1, 2)).outcome, Outcome::kTrap);
    // From (5, 3), (2, 1) to (7, 4): every walk passes (6, 3) or (6, 4), both wall.
    GridMap beside = map;
    beside.start = map.Cell(5, 3);
    world.ResetTo(beside);
    const StepResult r = world.Step(ActionFor(MoveStyle::kKnight, 2, 1));
    if (rule == WallRule::kPaper) {
      EXPECT_EQ(r.outcome, Outcome::kTrap);
      EXPECT_EQ(r.reward, -1.0f);
      EXPECT_TRUE(world.done());
    } else {
      EXPECT_EQ(r.outcome, Outcome::kRunning);
      EXPECT_EQ(world.agent(), map.Cell(7, 4));
    }
  }
  // The dense reward's distances follow the world's rule: on this map the knight's way to the
  // goal is longer when walls stop it.
  int steps_by_rule[2];
  for (const WallRule rule : {WallRule::kPaper, WallRule::kOverWalls}) {
    GridConfig config = Config(GridKind::kPartial, MoveStyle::kKnight, RewardKind::kDense);
    config.wall_rule = rule;
    GridWorld world(config);
    GridMap far = map;  // with a passage in every arm of the cross, as generated maps have
    far.traps.Clear(3, 6);
    far.traps.Clear(6, 7);  // the right arm's passage, away from the jumps' short way
    far.traps.Clear(9, 6);
    far.start = map.Cell(1, 10);  // top-right room; the goal is bottom-right, (11, 11)
    world.ResetTo(far);
    DistanceField expected;
    ComputeDistances(far, MoveRules{MoveStyle::kKnight, rule == WallRule::kPaper}, &expected);
    ASSERT_TRUE(expected.Reachable(far.start));
    steps_by_rule[rule == WallRule::kPaper ? 0 : 1] = world.distances().At(far.start);
    EXPECT_EQ(world.distances().At(far.start), expected.At(far.start));
  }
  EXPECT_GT(steps_by_rule[0], steps_by_rule[1]) << steps_by_rule[0] << " " << steps_by_rule[1];

  // grid-f keeps jumping over traps whatever the wall rule says.
  GridConfig full = Config(GridKind::kFull, MoveStyle::kKnight);
  full.wall_rule = WallRule::kPaper;
  GridWorld world(full);
  GridMap beside = map;
  beside.start = map.Cell(5, 3);
  world.ResetTo(beside);
  EXPECT_EQ(world.Step(ActionFor(MoveStyle::kKnight, 2, 1)).outcome, Outcome::kRunning);
}

TEST(GridWorldTest, LandingOutsideTheGridIsATrap) {
  GridWorld world(Config(GridKind::kFull, MoveStyle::kSixteenWay));
  GridMap map = BorderedMap(13, 11, 11, 1, 1);
  map.traps = Bitboard{};  // no border: only the grid's edge stops the agent
  world.ResetTo(map);
  const StepResult r = world.Step(ActionFor(MoveStyle::kSixteenWay, -2, 0));
  EXPECT_EQ(r.outcome, Outcome::kTrap);
  EXPECT_EQ(r.reward, -1.0f);
  world.ResetTo(map);
  EXPECT_EQ(world.Step(ActionFor(MoveStyle::kSixteenWay, 2, 2)).outcome, Outcome::kRunning);
}

TEST(GridWorldTest, GoalRewardsPlusOneAndEndsTheEpisode) {
  for (RewardKind reward : {RewardKind::kSparse, RewardKind::kDense}) {
    GridWorld world(Config(GridKind::kFull, MoveStyle::kKing, reward));
    world.ResetTo(BorderedMap(13, 6, 7, 5, 6));
    const StepResult r = world.Step(ActionFor(MoveStyle::kKing, 1, 1));
    EXPECT_EQ(r.outcome, Outcome::kGoal);
    EXPECT_EQ(r.reward, 1.0f);
    EXPECT_TRUE(world.done());
  }
}

TEST(GridWorldTest, TheTwentySixthActionEndsGridFAsATimeout) {
  for (RewardKind reward : {RewardKind::kSparse, RewardKind::kDense}) {
    GridWorld world(Config(GridKind::kFull, MoveStyle::kFourWay, reward));
    world.ResetTo(BorderedMap(13, 11, 11, 5, 5));
    EXPECT_EQ(world.max_actions(), 25);
    const int right = ActionFor(MoveStyle::kFourWay, 0, 1);
    const int left = ActionFor(MoveStyle::kFourWay, 0, -1);
    for (int i = 1; i <= 25; ++i) {
      const StepResult r = world.Step(i % 2 ? right : left);
      ASSERT_EQ(r.outcome, Outcome::kRunning) << "action " << i;
      if (reward == RewardKind::kSparse) {
        EXPECT_EQ(r.reward, 0.0f);
      }
    }
    const StepResult last = world.Step(right);
    EXPECT_EQ(last.outcome, Outcome::kTimeout);
    EXPECT_EQ(last.reward, -1.0f);
    EXPECT_TRUE(world.done());
    EXPECT_EQ(world.steps(), 26);
  }
}

TEST(GridWorldTest, GridPAllowsFiftyActions) {
  GridWorld world(Config(GridKind::kPartial, MoveStyle::kFourWay), 5);
  world.Reset();
  EXPECT_EQ(world.max_actions(), 50);
  // Walk into a wall-free oscillation inside the start room.
  const GridMap& map = world.map();
  const int row = map.Row(world.agent());
  const int col = map.Col(world.agent());
  const int room = GridPRoomOf(13, row, col);
  ASSERT_GE(room, 0);
  const Room r = GridPRoom(13, room);
  const int dcol = col + 1 < r.col + r.side ? 1 : -1;
  const int there = ActionFor(MoveStyle::kFourWay, 0, dcol);
  const int back = ActionFor(MoveStyle::kFourWay, 0, -dcol);
  for (int i = 1; i <= 50; ++i) {
    ASSERT_EQ(world.Step(i % 2 ? there : back).outcome, Outcome::kRunning) << i;
  }
  EXPECT_EQ(world.Step(there).outcome, Outcome::kTimeout);
}

TEST(GridWorldTest, DenseRewardIsShapedByPlannerDistanceWithCapAndStepCost) {
  GridConfig config = Config(GridKind::kFull, MoveStyle::kFourWay, RewardKind::kDense);
  GridWorld world(config);
  // Goal at (6, 10); agent at (6, 5): distance 5. Moving right gets closer, left further.
  world.ResetTo(BorderedMap(13, 6, 10, 6, 5));
  const float closer = world.Step(ActionFor(MoveStyle::kFourWay, 0, 1)).reward;
  EXPECT_FLOAT_EQ(closer, -0.01f + 0.1f * (5 - 4));
  const float further = world.Step(ActionFor(MoveStyle::kFourWay, 0, -1)).reward;
  EXPECT_FLOAT_EQ(further, -0.01f + 0.1f * (4 - 5));

  // A cell cut off from the goal counts as the cap (20), not as "infinitely far". (Generated
  // maps never start cut off, and since every move set is symmetric a reachable cell never
  // leads into a cut-off one; ResetTo can still build such a map.)
  GridMap map = BorderedMap(13, 6, 10, 2, 2);
  for (int c = 1; c <= 11; ++c) map.traps.Set(4, c);  // rows 1-3 cannot reach row 6
  world.ResetTo(map);
  ASSERT_FALSE(world.distances().Reachable(map.start));
  const float cut_off = world.Step(ActionFor(MoveStyle::kFourWay, 0, 1)).reward;
  EXPECT_FLOAT_EQ(cut_off, -0.01f);  // 20 -> 20
}

TEST(GridWorldTest, PotentialShapingDiscountsTheDistanceAfterTheMove) {
  GridConfig config = Config(GridKind::kFull, MoveStyle::kFourWay, RewardKind::kDense);
  config.dense.potential_discount = 0.9f;
  GridWorld world(config);
  world.ResetTo(BorderedMap(13, 6, 10, 6, 5));  // distance 5, as above
  EXPECT_FLOAT_EQ(world.Step(ActionFor(MoveStyle::kFourWay, 0, 1)).reward,
                  -0.01f + 0.1f * (5 - 0.9f * 4));
  EXPECT_FLOAT_EQ(world.Step(ActionFor(MoveStyle::kFourWay, 0, -1)).reward,
                  -0.01f + 0.1f * (4 - 0.9f * 5));
  config.dense.potential_discount = 0.0f;
  EXPECT_THROW(ValidateGridConfig(config), InputError);
}

TEST(GridWorldTest, GridFObservationIsThePapersEncodingWithPositionFeatures) {
  GridWorld world(Config(GridKind::kFull, MoveStyle::kFourWay), 11);
  world.Reset();
  const Observation o = Observe(world);
  const GridMap& map = world.map();
  ASSERT_EQ(o.map.size(), 169u);
  for (int cell = 0; cell < 169; ++cell) {
    float expected = kEmptyValue;
    if (map.IsTrap(cell)) expected = kTrapValue;
    if (cell == map.goal) expected = kGoalValue;
    if (cell == world.agent()) expected = kAgentValue;
    EXPECT_EQ(o.map[cell], expected) << "cell " << cell;
  }
  EXPECT_FLOAT_EQ(o.x, (static_cast<float>(map.Col(world.agent())) + 0.5f) / 13.0f);
  EXPECT_FLOAT_EQ(o.y, (static_cast<float>(map.Row(world.agent())) + 0.5f) / 13.0f);
  EXPECT_GT(o.x, 0.0f);
  EXPECT_LT(o.x, 1.0f);
}

TEST(GridWorldTest, GridPViewAtTheBorderReadsBeyondTheGridAsWall) {
  GridWorld world(Config(GridKind::kPartial, MoveStyle::kFourWay));
  GridMap map = BorderedMap(13, 11, 11, 1, 1);
  map.goal = map.Cell(2, 2);  // in view
  world.ResetTo(map);
  const Observation o = Observe(world);
  ASSERT_EQ(o.map.size(), 25u);
  // The window spans rows and cols -1..3; -1 is beyond the grid, 0 the border.
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const int r = i - 1;
      const int c = j - 1;
      float expected = kEmptyValue;
      if (r <= 0 || c <= 0) expected = kTrapValue;
      if (r == 2 && c == 2) expected = kGoalValue;
      if (r == 1 && c == 1) expected = kAgentValue;
      EXPECT_EQ(o.map[i * 5 + j], expected) << "view (" << i << ", " << j << ")";
    }
  }
}

TEST(GridWorldTest, ResetToRefusesMapsThatDoNotFit) {
  GridWorld world(Config(GridKind::kFull, MoveStyle::kFourWay));
  EXPECT_THROW(world.ResetTo(BorderedMap(11, 5, 5, 3, 3)), InputError);
  GridMap on_trap = BorderedMap(13, 5, 5, 0, 0);
  EXPECT_THROW(world.ResetTo(on_trap), InputError);
}

TEST(GridWorldTest, BadConfigIsRefusedNamingTheField) {
  GridConfig config = Config(GridKind::kPartial, MoveStyle::kKing);
  config.size = 12;
  try {
    GridWorld world(config);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("size = 12"), std::string::npos) << e.what();
  }
  config = Config(GridKind::kFull, MoveStyle::kKing);
  config.trap_probability = 1.5;
  EXPECT_THROW(GridWorld{config}, InputError);
  config = Config(GridKind::kFull, MoveStyle::kKing);
  config.max_actions = -3;
  EXPECT_THROW(GridWorld{config}, InputError);
}

}  // namespace
}  // namespace rilo::env
