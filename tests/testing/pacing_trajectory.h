// Test-only: a valid grid-f trajectory of any length without an environment: the agent paces
// row 1 of an empty 7x7 map back and forth (4-way moves), with an env reward and a behaviour
// log-probability per action. Tests tell such trajectories apart by their length.
#ifndef RILO_TESTS_TESTING_PACING_TRAJECTORY_H_
#define RILO_TESTS_TESTING_PACING_TRAJECTORY_H_

#include <string>

#include "rilo/trajectory.pb.h"

namespace rilo::testing {

inline constexpr int kPacingMapSize = 7;

inline Trajectory PacingTrajectory(int length) {
  constexpr int n = kPacingMapSize;
  Trajectory t;
  t.mutable_layout()->set_width(n);
  t.mutable_layout()->set_height(n);
  std::string cells(n * n, '\0');
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == 0 || j == 0 || i == n - 1 || j == n - 1) cells[static_cast<size_t>(i * n + j)] = 1;
    }
  }
  cells[static_cast<size_t>((n - 2) * n + n - 2)] = 2;  // the goal, out of the agent's way
  t.mutable_layout()->set_cells(cells);
  int position = n + 1;  // row 1, column 1
  t.add_positions(position);
  for (int s = 0; s < length; ++s) {
    const bool right = position % n < 4;
    position += right ? 1 : -1;
    t.add_positions(position);
    t.add_actions(right ? 1 : 3);
    t.add_rewards(0.0f);
    t.add_behaviour_log_probs(-1.25f);
  }
  t.set_outcome(OUTCOME_TIMEOUT);
  return t;
}

}  // namespace rilo::testing

#endif  // RILO_TESTS_TESTING_PACING_TRAJECTORY_H_
