// The player's movement, one engine tic (1/35 s) at a time, with the engine's constants
// (data/README.md): thrust 0.78125 units/tic^2 while MOVE_FORWARD is held, friction x0.90625
// per tic (top walking speed 0.78125 / (1 - 0.90625) = 8.33 units/tic), turns of 3.515625
// deg/tic after 1.7578125 deg/tic for the first 6 tics a turn button is held, and a 32x32 box
// that slides along the (axis-aligned) walls. Order within a tic is the engine's: turn, thrust,
// move, friction.
// Thread safety: pure functions on caller-owned state.
#ifndef RILO_ENV_DOOM_PLAYER_H_
#define RILO_ENV_DOOM_PLAYER_H_

#include <Eigen/Core>

#include "env/doom/level.h"

namespace rilo::env::doom {

inline constexpr int kTicsPerSecond = 35;
inline constexpr double kForwardThrust = 0.78125;      // forwardmove 25 << 11 / 65536
inline constexpr double kFriction = 0.90625;           // 0xE800 / 0x10000
inline constexpr double kStopSpeed = 0.0625;           // momentum below this stops, without input
inline constexpr double kTurnDegrees = 3.515625;       // angleturn 640 / 65536 of a circle
inline constexpr double kSlowTurnDegrees = 1.7578125;  // angleturn 320
inline constexpr int kSlowTurnTics = 6;

struct Buttons {
  bool forward = false;
  bool turn_left = false;
  bool turn_right = false;
  friend bool operator==(const Buttons&, const Buttons&) = default;
};

struct PlayerState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d momentum = Eigen::Vector2d::Zero();  // units per tic
  double angle = 0.0;                                  // degrees in [0, 360), 0 = east
  int turn_held = 0;                                   // tics a turn button has been held
};

// What a tic did.
struct TicResult {
  bool blocked = false;  // a wall stopped some of the move
  bool vest = false;     // the player touches the vest after the move
};

// Advances `player` by one tic with `buttons` held. Both turn buttons held cancel out (the
// turn still counts as held, as in the engine).
TicResult Tic(const Level& level, const Buttons& buttons, PlayerState& player);

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_PLAYER_H_
