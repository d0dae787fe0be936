#include "env/planner.h"

#include <gtest/gtest.h>

#include <vector>

#include "env/grid_world.h"
#include "env/test_maps.h"

namespace rilo::env {
namespace {

constexpr MoveStyle kAllStyles[] = {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight,
                                    MoveStyle::kSixteenWay};

// Distances by plain relaxation over explicit cells (Bellman-Ford), nothing shared with the
// bitboard search but the map and the move table.
std::vector<int> BruteForceDistances(const GridMap& map, MoveStyle style) {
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
  for (MoveStyle style : kAllStyles) {
    for (int i = 0; i < 2000; ++i) {
      const int w = 1 + static_cast<int>(rng.Uniform(8));
      const int h = 1 + static_cast<int>(rng.Uniform(8));
      const GridMap map = RandomSmallMap(rng, w, h, 0.3);
      ComputeDistances(map, style, &field);
      const std::vector<int> expected = BruteForceDistances(map, style);
      for (int cell = 0; cell < w * h; ++cell) {
        const bool reachable = expected[cell] < (1 << 20);
        ASSERT_EQ(field.Reachable(cell), reachable) << MoveStyleName(style) << " map " << i;
        if (reachable) {
          ASSERT_EQ(field.At(cell), expected[cell]);
        }
        // The early-exit search agrees with the full one.
        if (!map.IsTrap(cell)) {
          ASSERT_EQ(CanReachGoal(map, style, cell), reachable);
        }
      }
    }
  }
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
    ComputeDistances(map, style, &field);
    const std::vector<int> expected = BruteForceDistances(map, style);
    for (int cell = 0; cell < kMaxCells; ++cell) ASSERT_EQ(field.At(cell), expected[cell]);
  }
  GridMap strip;
  strip.width = kMaxSide;
  strip.height = 1;
  strip.goal = 0;
  DistanceField field;
  ComputeDistances(strip, MoveStyle::kFourWay, &field);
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
      PlannerExpert expert(style, 7);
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
    PlannerExpert expert(MoveStyle::kFourWay, seed);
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
