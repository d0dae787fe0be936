#include "env/doom/distance_field.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rilo::env::doom {
namespace {

// Shortest paths from each spawn spot to the vest (../shared/data/my_way_home/paths_table.md:
// a path to the vest's centre). The field measures to the pickup box, 36 nearer.
constexpr struct {
  int tid;
  double path;
} kFactsPaths[] = {{10, 1283}, {11, 1059}, {12, 1159}, {13, 1303}, {14, 1433}, {15, 1532},
                   {16, 948},  {17, 880},  {18, 769},  {19, 991},  {20, 933},  {21, 822},
                   {22, 700},  {23, 522},  {24, 412},  {25, 290},  {26, 182}};

TEST(DistanceFieldTest, MatchesTheFactsShortestPaths) {
  const Level& level = MyWayHome();
  const DistanceField& field = MyWayHomeDistances();
  for (const auto& fact : kFactsPaths) {
    const double d = field.At(level.SpawnOf(fact.tid).position) + kVestReach;
    // Within 3%: the 16-neighbour grid overestimates by up to 2.7%, the facts' path keeps
    // its own clearance from corners.
    EXPECT_NEAR(d, fact.path, 0.03 * fact.path) << "tid " << fact.tid;
  }
}

TEST(DistanceFieldTest, IsZeroAtTheVestAndInfiniteOutside) {
  const Level& level = MyWayHome();
  const DistanceField& field = MyWayHomeDistances();
  EXPECT_EQ(field.At(level.vest), 0.0);
  EXPECT_TRUE(std::isinf(field.At({100, 0})));     // west of the level
  EXPECT_TRUE(std::isinf(field.At({600, -400})));  // between rooms, inside no sector
  EXPECT_TRUE(std::isinf(field.CellAt({5000, 0})));
  // Open cells: most of the floor that the box fits (rooms and corridors less a border).
  EXPECT_GT(field.reachable_cells(), 10000);
  EXPECT_LT(field.reachable_cells(), 13000);
}

// Every reachable cell but the vest's has a neighbour nearer the vest, so following the
// field always arrives (no local minimum).
TEST(DistanceFieldTest, HasNoLocalMinimum) {
  const DistanceField& field = MyWayHomeDistances();
  const Level& level = MyWayHome();
  const double cell = field.cell();
  int checked = 0;
  for (int row = 0; row < field.rows(); ++row) {
    for (int col = 0; col < field.columns(); ++col) {
      const Eigen::Vector2d p = level.min + cell * Eigen::Vector2d(col + 0.5, row + 0.5);
      const double d = field.CellAt(p);
      if (!std::isfinite(d) || d == 0.0) continue;
      double best = d;
      for (int dr = -2; dr <= 2; ++dr) {
        for (int dc = -2; dc <= 2; ++dc)
          best = std::min(best, field.CellAt(p + cell * Eigen::Vector2d(dc, dr)));
      }
      ASSERT_LT(best, d) << "cell " << col << ", " << row;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

}  // namespace
}  // namespace rilo::env::doom
