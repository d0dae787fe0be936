#include "env/doom/player.h"

#include <cmath>
#include <numbers>

namespace rilo::env::doom {

TicResult Tic(const Level& level, const Buttons& buttons, PlayerState& player) {
  TicResult result;
  // Turn. A held turn starts slow so that a tap can aim finely.
  if (buttons.turn_left || buttons.turn_right) {
    const double rate = player.turn_held < kSlowTurnTics ? kSlowTurnDegrees : kTurnDegrees;
    ++player.turn_held;
    const double turn = (buttons.turn_left ? rate : 0.0) - (buttons.turn_right ? rate : 0.0);
    player.angle = std::fmod(player.angle + turn + 360.0, 360.0);
  } else {
    player.turn_held = 0;
  }
  // Thrust along the new facing.
  if (buttons.forward) {
    const double radians = player.angle * std::numbers::pi / 180.0;
    player.momentum += kForwardThrust * Eigen::Vector2d(std::cos(radians), std::sin(radians));
  }
  // Move. A blocked move slides along the wall: of the two axis moves, the one that is free
  // (the longer when both are) is made, and the momentum across the wall is lost.
  const Eigen::Vector2d& m = player.momentum;
  if (m.x() != 0.0 || m.y() != 0.0) {
    const Eigen::Vector2d target = player.position + m;
    if (!level.BoxHitsWall(target)) {
      player.position = target;
    } else {
      result.blocked = true;
      const Eigen::Vector2d along_x = player.position + Eigen::Vector2d(m.x(), 0.0);
      const Eigen::Vector2d along_y = player.position + Eigen::Vector2d(0.0, m.y());
      const bool x_free = m.x() != 0.0 && !level.BoxHitsWall(along_x);
      const bool y_free = m.y() != 0.0 && !level.BoxHitsWall(along_y);
      if (x_free && (!y_free || std::abs(m.x()) >= std::abs(m.y()))) {
        player.position = along_x;
        player.momentum.y() = 0.0;
      } else if (y_free) {
        player.position = along_y;
        player.momentum.x() = 0.0;
      } else {
        player.momentum.setZero();
      }
    }
  }
  // A stop when slow without input, else friction (the engine's order).
  if (!buttons.forward && std::abs(player.momentum.x()) < kStopSpeed &&
      std::abs(player.momentum.y()) < kStopSpeed) {
    player.momentum.setZero();
  } else {
    player.momentum *= kFriction;
  }
  result.vest = level.TouchesVest(player.position);
  return result;
}

}  // namespace rilo::env::doom
