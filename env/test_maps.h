// Hand-built maps for the env tests. Test-only.
#ifndef RILO_ENV_TEST_MAPS_H_
#define RILO_ENV_TEST_MAPS_H_

#include "env/grid_map.h"

namespace rilo::env::testing {

// A size x size map with traps on the border only, goal and start as given (row, col).
inline GridMap BorderedMap(int size, int goal_row, int goal_col, int start_row, int start_col) {
  GridMap map;
  map.width = size;
  map.height = size;
  for (int r = 0; r < size; ++r) {
    for (int c = 0; c < size; ++c) {
      if (r == 0 || c == 0 || r == size - 1 || c == size - 1) map.traps.Set(r, c);
    }
  }
  map.goal = map.Cell(goal_row, goal_col);
  map.start = map.Cell(start_row, start_col);
  return map;
}

}  // namespace rilo::env::testing

#endif  // RILO_ENV_TEST_MAPS_H_
