#include "env/map_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <queue>
#include <set>
#include <string>
#include <utility>

#include "common/error.h"
#include "env/planner.h"

namespace rilo::env {
namespace {

constexpr MoveStyle kAllStyles[] = {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight,
                                    MoveStyle::kSixteenWay};

GridConfig Config(GridKind kind, MoveStyle moves) {
  GridConfig c;
  c.kind = kind;
  c.moves = moves;
  return ValidateGridConfig(c);
}

TEST(MapGeneratorTest, GridFTrapRateIsFifteenPercentOverTenThousandMaps) {
  for (MoveStyle style : kAllStyles) {
    MapGenerator generator(Config(GridKind::kFull, style));
    Rng rng(17);
    GridMap map;
    long traps = 0;
    long candidates = 0;
    for (int i = 0; i < 10000; ++i) {
      generator.Generate(rng, &map);
      for (int r = 1; r < 12; ++r) {
        for (int c = 1; c < 12; ++c) {
          const int cell = map.Cell(r, c);
          if (cell == map.goal || cell == map.start) continue;
          ++candidates;
          traps += map.traps.Test(r, c);
        }
      }
    }
    const double rate = static_cast<double>(traps) / static_cast<double>(candidates);
    EXPECT_NEAR(rate, 0.15, 0.01) << MoveStyleName(style);
    // Redraws of unsolvable layouts bias the rate down a little; keep them rare.
    EXPECT_LT(generator.redraws(), 2000u) << MoveStyleName(style);
  }
}

// A map counts as solvable only if the agent's own shortest path fits its action limit: the
// expert and the learner can both finish it. Before this rule, 2 in 43,000 grid-f 4-way maps
// needed 26 or 28 actions for a limit of 25.
TEST(MapGeneratorTest, ShortestPathFitsTheActionLimitOnAHundredThousandMaps) {
  for (const GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    for (const MoveStyle style : kAllStyles) {
      const GridConfig config = Config(kind, style);
      MapGenerator generator(config);
      Rng rng(11);
      GridMap map;
      DistanceField distances;
      int longest = 0;
      for (int i = 0; i < 100000; ++i) {
        generator.Generate(rng, &map);
        ComputeDistances(map, MoveRulesOf(config), &distances);
        ASSERT_TRUE(distances.Reachable(map.start));
        longest = std::max<int>(longest, distances.At(map.start));
        ASSERT_LE(distances.At(map.start), config.max_actions)
            << GridKindName(kind) << " " << MoveStyleName(style) << " map " << i;
      }
      std::printf("%s %s: longest shortest path %d of %d actions, %llu redraws\n",
                  std::string(GridKindName(kind)).c_str(),
                  std::string(MoveStyleName(style)).c_str(), longest, config.max_actions,
                  static_cast<unsigned long long>(generator.redraws()));
    }
  }
}

// Sizes every style can play: on 5x5 grid-f a knight or a 16-way mover cannot reach some goals
// from some starts at all, and generation must draw another pair instead of giving up.
TEST(MapGeneratorTest, SmallestGridFMapsGenerateForEveryStyle) {
  for (const MoveStyle style : kAllStyles) {
    GridConfig c;
    c.kind = GridKind::kFull;
    c.moves = style;
    c.size = 5;
    MapGenerator generator(ValidateGridConfig(c));
    Rng rng(1);
    GridMap map;
    for (int i = 0; i < 2000; ++i) {
      generator.Generate(rng, &map);
      ASSERT_TRUE(CanReachGoal(map, MoveRules{style}, map.start, 25)) << MoveStyleName(style);
    }
  }
}

TEST(MapGeneratorTest, GridFBorderIsTrapsGoalAndStartAreFreeAndDistinct) {
  for (StartCells rule : {StartCells::kPaper, StartCells::kLeftTriangle}) {
    GridConfig config = Config(GridKind::kFull, MoveStyle::kKing);
    config.start_cells = rule;
    MapGenerator generator(config);
    Rng rng(3);
    GridMap map;
    std::set<int> starts_seen;
    std::set<int> goals_seen;
    for (int i = 0; i < 10000; ++i) {
      generator.Generate(rng, &map);
      for (int k = 0; k < 13; ++k) {
        ASSERT_TRUE(map.traps.Test(0, k) && map.traps.Test(12, k) && map.traps.Test(k, 0) &&
                    map.traps.Test(k, 12));
      }
      ASSERT_NE(map.start, map.goal);
      ASSERT_FALSE(map.IsTrap(map.start));
      ASSERT_FALSE(map.IsTrap(map.goal));
      const std::vector<int>& starts = generator.start_cells(map.goal);
      ASSERT_NE(std::find(starts.begin(), starts.end(), map.start), starts.end());
      starts_seen.insert(map.start);
      goals_seen.insert(map.goal);
    }
    EXPECT_EQ(goals_seen.size(), 121u);  // the goal is uniform over the inner cells
    if (rule == StartCells::kLeftTriangle) {
      // The old rule: a filled left triangle, column growing at most toward the middle row.
      EXPECT_EQ(starts_seen.size(), 36u);
      for (int cell : starts_seen) {
        ASSERT_LE(cell % 13 - 1, std::min(cell / 13 - 1, 11 - cell / 13));
      }
    } else {
      // The paper's: every cell on the square's four sides and both diagonals, over goals.
      EXPECT_EQ(starts_seen.size(), 11u * 4 - 4 + 11 * 2 - 1 - 4);
    }
  }
}

// Inner coordinates (0..inner-1) of a grid-f start-cell list.
std::set<std::pair<int, int>> Inner(const std::vector<int>& cells, int size) {
  std::set<std::pair<int, int>> out;
  for (int cell : cells) out.insert({cell / size - 1, cell % size - 1});
  return out;
}

TEST(MapGeneratorTest, PaperStartCellsAreTheTriangleOfTheThreeCornersAwayFromTheGoal) {
  const int size = 13;  // inner 11x11, corners (0,0) (0,10) (10,0) (10,10)
  auto starts = [&](int i, int j) {
    return Inner(GridFStartCells(size, StartCells::kPaper, (i + 1) * size + j + 1), size);
  };
  // A goal near the top-right corner: the triangle of top-left, bottom-left and bottom-right
  // is the left column, the bottom row and the main diagonal: 11 + 11 + 11 - 3 = 30 cells.
  const auto top_right = starts(1, 8);
  EXPECT_EQ(top_right.size(), 30u);
  for (int k = 0; k < 11; ++k) {
    EXPECT_TRUE(top_right.count({k, 0}) && top_right.count({10, k}) && top_right.count({k, k}))
        << k;
  }
  EXPECT_FALSE(top_right.count({0, 10}));  // the dropped corner
  EXPECT_FALSE(top_right.count({0, 5}));   // nothing of the top row but its left corner
  // Near the top-left: the bottom row, the right column and the anti-diagonal.
  const auto top_left = starts(2, 3);
  EXPECT_EQ(top_left.size(), 30u);
  EXPECT_TRUE(top_left.count({10, 0}) && top_left.count({0, 10}) && top_left.count({10, 10}));
  EXPECT_TRUE(top_left.count({3, 7}) && top_left.count({6, 10}) && top_left.count({10, 4}));
  EXPECT_FALSE(top_left.count({0, 0}) || top_left.count({3, 3}));
  // Near the bottom-left and the bottom-right: the mirror images.
  EXPECT_TRUE(starts(9, 1).count({0, 10}) && starts(9, 1).count({4, 4}) &&
              !starts(9, 1).count({10, 0}));
  EXPECT_TRUE(starts(8, 9).count({0, 0}) && starts(8, 9).count({2, 8}) &&
              !starts(8, 9).count({10, 10}));
  // Ties: the middle row counts as top, the middle column as left. The centre is nearest the
  // top-left, so its triangle's anti-diagonal runs through the goal, which is left out.
  EXPECT_EQ(starts(5, 8), top_right);
  EXPECT_EQ(starts(8, 5), starts(8, 2));
  const auto centre = starts(5, 5);
  EXPECT_EQ(centre.size(), 29u);
  EXPECT_FALSE(centre.count({5, 5}));
  EXPECT_EQ(centre.size() + 1, top_left.size());
  // A 9x9 map: 7 + 7 + 7 - 3.
  EXPECT_EQ(GridFStartCells(9, StartCells::kPaper, 2 * 9 + 6).size(), 18u);
}

TEST(MapGeneratorTest, StartCellNamesRoundTripAndABadOneIsNamed) {
  for (const std::string& name : StartCellsNames()) {
    EXPECT_EQ(StartCellsName(ParseStartCells(name)), name);
  }
  // Stored configs, policies and logs without the field were made under the left triangle.
  EXPECT_EQ(ParseStoredStartCells(""), StartCells::kLeftTriangle);
  EXPECT_EQ(ParseStoredStartCells("paper"), StartCells::kPaper);
  EXPECT_EQ(GridConfig{}.start_cells, StartCells::kPaper);
  try {
    ParseStartCells("left");
    FAIL() << "accepted 'left'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accepted: paper, left-triangle"), std::string::npos);
  }
}

TEST(MapGeneratorTest, WallRuleNamesRoundTripAndABadOneIsNamed) {
  for (const std::string& name : WallRuleNames()) {
    EXPECT_EQ(WallRuleName(ParseWallRule(name)), name);
  }
  // Stored configs, policies and logs without the field were made when only landings counted.
  EXPECT_EQ(ParseStoredWallRule(""), WallRule::kOverWalls);
  EXPECT_EQ(ParseStoredWallRule("paper"), WallRule::kPaper);
  EXPECT_EQ(GridConfig{}.wall_rule, WallRule::kPaper);
  try {
    ParseWallRule("none");
    FAIL() << "accepted 'none'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accepted: paper, over-walls"), std::string::npos);
  }
}

TEST(MapGeneratorTest, EveryGeneratedMapIsSolvableForItsMoveStyleWithinItsActionLimit) {
  for (GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    for (MoveStyle style : kAllStyles) {
      const GridConfig config = Config(kind, style);
      MapGenerator generator(config);
      Rng rng(99);
      GridMap map;
      DistanceField d;
      for (int i = 0; i < 10000; ++i) {
        generator.Generate(rng, &map);
        ComputeDistances(map, MoveRulesOf(config), &d);
        ASSERT_TRUE(d.Reachable(map.start))
            << GridKindName(kind) << " " << MoveStyleName(style) << " map " << i;
        // Within the episode's action limit, not only reachable.
        ASSERT_LE(d.At(map.start), config.max_actions)
            << GridKindName(kind) << " " << MoveStyleName(style) << " map " << i;
      }
    }
  }
}

// Rooms reached from `from` by 4-way steps over free cells.
std::set<int> RoomsReachable(const GridMap& map, int from) {
  std::set<int> rooms;
  std::vector<bool> seen(static_cast<size_t>(map.width * map.height), false);
  std::queue<int> queue;
  queue.push(from);
  seen[from] = true;
  while (!queue.empty()) {
    const int cell = queue.front();
    queue.pop();
    const int room = GridPRoomOf(map.width, map.Row(cell), map.Col(cell));
    if (room >= 0) rooms.insert(room);
    for (const Move& m : Moves(MoveStyle::kFourWay)) {
      const int r = map.Row(cell) + m.drow;
      const int c = map.Col(cell) + m.dcol;
      if (!map.InGrid(r, c) || map.traps.Test(r, c) || seen[map.Cell(r, c)]) continue;
      seen[map.Cell(r, c)] = true;
      queue.push(map.Cell(r, c));
    }
  }
  return rooms;
}

TEST(MapGeneratorTest, GridPHasFourRoomsJoinedByOnePassagePerWall) {
  MapGenerator generator(Config(GridKind::kPartial, MoveStyle::kFourWay));
  Rng rng(5);
  GridMap map;
  std::set<int> passage_rows_top;
  for (int i = 0; i < 2000; ++i) {
    generator.Generate(rng, &map);
    const int mid = 6;
    // Each of the four wall arms has exactly one opening.
    int top = 0, bottom = 0, left = 0, right = 0;
    for (int k = 1; k < mid; ++k) {
      if (!map.traps.Test(k, mid)) {
        ++top;
        passage_rows_top.insert(k);
      }
      bottom += !map.traps.Test(mid + k, mid);
      left += !map.traps.Test(mid, k);
      right += !map.traps.Test(mid, mid + k);
    }
    ASSERT_EQ(top, 1);
    ASSERT_EQ(bottom, 1);
    ASSERT_EQ(left, 1);
    ASSERT_EQ(right, 1);
    ASSERT_TRUE(map.traps.Test(mid, mid));
    // Every room cell reaches all four rooms through the passages.
    for (int room = 0; room < 4; ++room) {
      const Room r = GridPRoom(13, room);
      EXPECT_EQ(r.side, 5);
      for (int dr = 0; dr < r.side; ++dr) {
        for (int dc = 0; dc < r.side; ++dc) {
          ASSERT_FALSE(map.traps.Test(r.row + dr, r.col + dc));
        }
      }
      ASSERT_EQ(RoomsReachable(map, map.Cell(r.row, r.col)).size(), 4u);
    }
    // The goal is in a corner, the agent in another room.
    const int goal_room = GridPRoomOf(13, map.Row(map.goal), map.Col(map.goal));
    const int start_room = GridPRoomOf(13, map.Row(map.start), map.Col(map.start));
    ASSERT_GE(goal_room, 0);
    ASSERT_GE(start_room, 0);
    ASSERT_NE(goal_room, start_room);
    const int gr = map.Row(map.goal);
    const int gc = map.Col(map.goal);
    ASSERT_TRUE((gr == 1 || gr == 11) && (gc == 1 || gc == 11));
  }
  EXPECT_EQ(passage_rows_top.size(), 5u);  // the passage moves between episodes
}

TEST(MapGeneratorTest, TrapProbabilityZeroAndHalf) {
  for (double p : {0.0, 0.5}) {
    GridConfig config = Config(GridKind::kFull, MoveStyle::kKing);
    config.trap_probability = p;
    MapGenerator generator(config);
    Rng rng(8);
    GridMap map;
    long inner = 0;
    for (int i = 0; i < 2000; ++i) {
      generator.Generate(rng, &map);
      inner += map.traps.Count() - 48;
    }
    EXPECT_NEAR(static_cast<double>(inner) / (2000.0 * 119.0), p, 0.02) << p;
  }
}

}  // namespace
}  // namespace rilo::env
