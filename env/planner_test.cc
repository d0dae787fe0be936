#include "env/planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "env/grid_world.h"
#include "env/test_maps.h"

namespace rilo::env {
namespace {

constexpr MoveStyle kAllStyles[] = {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight,
                                    MoveStyle::kSixteenWay};

// True when some walk of unit steps from (row, col), each taking one row or column nearer to
// (row + drow, col + dcol), reaches that cell over free cells only (the last cell not checked).
bool FreeWalk(const GridMap& map, int row, int col, int drow, int dcol) {
  if (std::abs(drow) + std::abs(dcol) <= 1) return true;
  auto free = [&](int r, int c) { return map.InGrid(r, c) && !map.traps.Test(r, c); };
  const int sr = drow > 0 ? 1 : -1;
  const int sc = dcol > 0 ? 1 : -1;
  if (drow != 0 && free(row + sr, col) && FreeWalk(map, row + sr, col, drow - sr, dcol)) {
    return true;
  }
  return dcol != 0 && free(row, col + sc) && FreeWalk(map, row, col + sc, drow, dcol - sc);
}

// Distances by plain relaxation over explicit cells (Bellman-Ford), nothing shared with the
// bitboard search but the map and the move table. With walls_stop_jumps, a move two cells
// along an axis needs a free walk (FreeWalk).
std::vector<int> BruteForceDistances(const GridMap& map, MoveStyle style,
                                     bool walls_stop_jumps = false) {
  const int n = map.width * map.height;
  constexpr int kInf = 1 << 20;
  std::vector<int> d(static_cast<size_t>(n), kInf);
  d[map.goal] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int cell = 0; cell < n; ++cell) {
      if (map.IsTrap(cell)) continue;
      for (const Move& m : Moves(style)) {
        const int r = map.Row(cell) + m.drow;
        const int c = map.Col(cell) + m.dcol;
        if (!map.InGrid(r, c) || map.traps.Test(r, c)) continue;
        const bool jump = std::abs(m.drow) == 2 || std::abs(m.dcol) == 2;
        if (walls_stop_jumps && jump &&
            !FreeWalk(map, map.Row(cell), map.Col(cell), m.drow, m.dcol)) {
          continue;
        }
        if (d[map.Cell(r, c)] + 1 < d[cell]) {
          d[cell] = d[map.Cell(r, c)] + 1;
          changed = true;
        }
      }
    }
  }
  return d;
}

GridMap RandomSmallMap(Rng& rng, int width, int height, double trap_rate) {
  GridMap map;
  map.width = width;
  map.height = height;
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      if (rng.UniformDouble() < trap_rate) map.traps.Set(r, c);
    }
  }
  map.goal = static_cast<int>(rng.Uniform(static_cast<uint32_t>(width * height)));
  map.traps.Clear(map.Row(map.goal), map.Col(map.goal));
  return map;
}

TEST(PlannerTest, DistancesEqualBruteForceOnSmallMaps) {
  Rng rng(2024);
  DistanceField field;
  for (const bool walls_stop_jumps : {false, true}) {
    for (MoveStyle style : kAllStyles) {
      const MoveRules rules{style, walls_stop_jumps};
      for (int i = 0; i < 2000; ++i) {
        const int w = 1 + static_cast<int>(rng.Uniform(8));
        const int h = 1 + static_cast<int>(rng.Uniform(8));
        const GridMap map = RandomSmallMap(rng, w, h, 0.3);
        ComputeDistances(map, rules, &field);
        const std::vector<int> expected = BruteForceDistances(map, style, walls_stop_jumps);
        for (int cell = 0; cell < w * h; ++cell) {
          const bool reachable = expected[cell] < (1 << 20);
          ASSERT_EQ(field.Reachable(cell), reachable)
              << MoveStyleName(style) << " walls stop jumps " << walls_stop_jumps << " map " << i;
          if (reachable) {
            ASSERT_EQ(field.At(cell), expected[cell]);
          }
          // The early-exit search agrees with the full one.
          if (!map.IsTrap(cell)) {
            ASSERT_EQ(CanReachGoal(map, rules, cell), reachable);
          }
        }
      }
    }
  }
}

// Where walls stop jumps, a move passes the cells of one of its monotone paths of unit steps.
TEST(PlannerTest, AWayThroughNeedsOneMonotonePathOfFreeCells) {
  // Row 2 is a wall with one gap at column 3. From (1, 2) the knight's (2, 1) to (3, 3) has
  // the path (1, 3), (2, 3) through the gap; (2, -1) to (3, 1) has none.
  GridMap map = testing::BorderedMap(7, 5, 5, 1, 2);
  for (int c = 1; c < 6; ++c) map.traps.Set(2, c);
  map.traps.Clear(2, 3);
  const Move through{2, 1};
  const Move blocked{2, -1};
  EXPECT_TRUE(WayThrough(map, through).Test(1, 2));
  EXPECT_FALSE(WayThrough(map, blocked).Test(1, 2));
  // The way back is the same path walked back.
  EXPECT_TRUE(WayThrough(map, Move{-2, -1}).Test(3, 3));
  // 16-way's straight two-cell move needs the one cell between.
  EXPECT_TRUE(WayThrough(map, Move{2, 0}).Test(1, 3));
  EXPECT_FALSE(WayThrough(map, Move{2, 0}).Test(1, 2));
  // Not a jump: every cell.
  EXPECT_EQ(WayThrough(map, Move{1, 1}).Count(), kMaxCells);
  // With the knight on (1, 2), the planner no longer counts the blocked jump as safe.
  const Ways ways = WaysOf(map, MoveRules{MoveStyle::kKnight, true});
  const int action = static_cast<int>(
      std::find(internal::kKnightMoves.begin(), internal::kKnightMoves.end(), blocked) -
      internal::kKnightMoves.begin());
  EXPECT_FALSE(MoveSafe(map, MoveStyle::kKnight, ways, map.Cell(1, 2), action));
  EXPECT_TRUE(MoveSafe(map, MoveStyle::kKnight, WaysOf(map, MoveRules{MoveStyle::kKnight}),
                       map.Cell(1, 2), action));
}

TEST(PlannerTest, FullSizeMapsDoNotWrapAround) {
  // kMaxSide columns and rows use every bit and row of a board: no move may wrap from one
  // edge to the other.
  for (MoveStyle style : kAllStyles) {
    GridMap map;
    map.width = kMaxSide;
    map.height = kMaxSide;
    map.goal = map.Cell(kMaxSide / 2, 0);
    DistanceField field;
    ComputeDistances(map, MoveRules{style, true}, &field);
    const std::vector<int> expected = BruteForceDistances(map, style, true);
    for (int cell = 0; cell < kMaxCells; ++cell) ASSERT_EQ(field.At(cell), expected[cell]);
  }
  GridMap strip;
  strip.width = kMaxSide;
  strip.height = 1;
  strip.goal = 0;
  DistanceField field;
  ComputeDistances(strip, MoveRules{MoveStyle::kFourWay}, &field);
  EXPECT_EQ(field.At(kMaxSide - 1), kMaxSide - 1);
}

TEST(PlannerTest, ExpertFollowsAShortestPathInTheWorld) {
  for (GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    for (MoveStyle style : kAllStyles) {
      GridConfig config;
      config.kind = kind;
      config.moves = style;
      config.max_actions = 1000;  // judge path length, not the limit
      GridWorld world(config, 31);
      PlannerExpert expert(MoveRulesOf(world.config()), 7);
      for (int episode = 0; episode < 500; ++episode) {
        world.Reset();
        expert.Plan(world.map());
        const int optimum = expert.distances().At(world.agent());
        StepResult r;
        int steps = 0;
        do {
          r = world.Step(expert.Act(world.agent()));
          ++steps;
        } while (!r.done());
        ASSERT_EQ(r.outcome, Outcome::kGoal) << GridKindName(kind) << " " << MoveStyleName(style);
        ASSERT_EQ(steps, optimum);
      }
    }
  }
}

TEST(PlannerTest, TiesAreBrokenAtRandomButReproducibly) {
  const GridMap map = testing::BorderedMap(13, 11, 11, 1, 1);
  auto path = [&](uint64_t seed) {
    PlannerExpert expert(MoveRules{MoveStyle::kFourWay}, seed);
    expert.Plan(map);
    std::vector<int> actions;
    int cell = map.start;
    while (cell != map.goal) {
      const int a = expert.Act(cell);
      actions.push_back(a);
      cell = LandingCell(map, MoveStyle::kFourWay, cell, a);
    }
    return actions;
  };
  EXPECT_EQ(path(1), path(1));
  EXPECT_EQ(path(1).size(), 20u);
  EXPECT_NE(path(1), path(2));
}

}  // namespace
}  // namespace rilo::env
