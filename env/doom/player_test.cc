#include "env/doom/player.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/rng.h"
#include "env/doom/distance_field.h"

namespace rilo::env::doom {
namespace {

constexpr Buttons kForward{true, false, false};
constexpr Buttons kLeft{false, true, false};

// A level without walls, for free motion.
Level OpenLevel() {
  Level level = MyWayHome();
  level.walls.clear();
  return level;
}

TEST(PlayerTest, ForwardThrustAndFrictionGiveTheEnginesTopSpeed) {
  const Level level = OpenLevel();
  PlayerState player;
  double travelled = 0.0;
  for (int n = 1; n <= 200; ++n) {
    const Eigen::Vector2d before = player.position;
    Tic(level, kForward, player);
    // The move of tic n is thrust * (1 - f^n) / (1 - f): the geometric sum of the thrusts.
    const double expected = kForwardThrust * (1 - std::pow(kFriction, n)) / (1 - kFriction);
    const double moved = (player.position - before).norm();
    ASSERT_NEAR(moved, expected, 1e-9) << "tic " << n;
    travelled += moved;
  }
  const double top = kForwardThrust / (1 - kFriction);
  EXPECT_NEAR(top, 8.333, 1e-3);  // the facts' "about 8.33 units/tic"
  EXPECT_NEAR((player.position - Eigen::Vector2d::Zero()).norm(), travelled, 1e-6);
  EXPECT_EQ(player.position.y(), 0.0);  // facing east
  // Released, the player coasts to a stop: momentum below kStopSpeed becomes exactly 0.
  int coast = 0;
  while (player.momentum.norm() > 0.0 && coast < 1000) {
    Tic(level, Buttons{}, player);
    ++coast;
  }
  EXPECT_EQ(player.momentum.norm(), 0.0);
  EXPECT_LT(coast, 60);
}

TEST(PlayerTest, TurnsStartSlowForSixTics) {
  const Level level = OpenLevel();
  PlayerState player;
  for (int n = 1; n <= 10; ++n) {
    Tic(level, kLeft, player);
    const double expected = std::min(n, kSlowTurnTics) * kSlowTurnDegrees +
                            std::max(0, n - kSlowTurnTics) * kTurnDegrees;
    ASSERT_NEAR(player.angle, expected, 1e-9) << "tic " << n;
  }
  Tic(level, Buttons{}, player);  // a release: the next turn starts slow again
  EXPECT_EQ(player.turn_held, 0);
  const double before = player.angle;
  Tic(level, Buttons{false, false, true}, player);
  EXPECT_NEAR(player.angle, before - kSlowTurnDegrees, 1e-9);
  // Both buttons cancel, and a right turn from 0 wraps below 360.
  PlayerState both;
  Tic(level, Buttons{false, true, true}, both);
  EXPECT_EQ(both.angle, 0.0);
  EXPECT_EQ(both.turn_held, 1);
  PlayerState wrap;
  Tic(level, Buttons{false, false, true}, wrap);
  EXPECT_NEAR(wrap.angle, 360.0 - kSlowTurnDegrees, 1e-9);
}

// Running diagonally into room 0's north wall keeps the motion along it.
TEST(PlayerTest, SlidesAlongWalls) {
  const Level& level = MyWayHome();
  PlayerState player;
  player.position = {200, -140};
  player.angle = 45.0;
  bool blocked = false;
  for (int n = 0; n < 20; ++n) {
    const double x = player.position.x();
    blocked |= Tic(level, kForward, player).blocked;
    EXPECT_LE(player.position.y(), -96.0 - kPlayerRadius);
    EXPECT_GT(player.position.x(), x) << "tic " << n;
  }
  EXPECT_TRUE(blocked);
  EXPECT_GT(player.position.y(), -112.0 - 6.0);  // it reached the wall, then slid east
}

// A million tics of held random buttons from every spawn spot: the box never overlaps a
// wall, the centre never crosses one, and the player never leaves the level.
TEST(PlayerTest, NoWallIsEverCrossed) {
  const Level& level = MyWayHome();
  const DistanceField& field = MyWayHomeDistances();
  Rng rng(7);
  PlayerState player;
  Buttons buttons;
  int hold = 0;
  for (int tic = 0; tic < 1000000; ++tic) {
    if (tic % 2000 == 0) {
      player = PlayerState{};
      player.position =
          level.spawns[static_cast<size_t>(tic / 2000) % level.spawns.size()].position;
      player.angle = 360.0 * rng.UniformDouble();
    }
    if (hold-- <= 0) {
      const uint32_t pick = rng.Uniform(8);
      buttons = Buttons{(pick & 1) != 0 || pick == 0, (pick & 2) != 0, (pick & 4) != 0};
      hold = static_cast<int>(rng.Uniform(40));
    }
    const Eigen::Vector2d before = player.position;
    Tic(level, buttons, player);
    ASSERT_FALSE(level.BoxHitsWall(player.position)) << "tic " << tic;
    ASSERT_FALSE(before != player.position && level.SegmentHitsWall(before, player.position))
        << "tic " << tic << ": " << before.transpose() << " -> " << player.position.transpose();
    ASSERT_TRUE(std::isfinite(field.At(player.position))) << "tic " << tic;
  }
}

}  // namespace
}  // namespace rilo::env::doom
