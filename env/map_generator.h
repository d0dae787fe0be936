// Draws a new map for every episode, as the paper's grid worlds do, and guarantees that the
// goal can be reached from the start under the move style the map is drawn for, within the
// episode's action limit: a drawn layout is kept only if the planner's search finds a path of
// at most max_actions actions (CanReachGoal); otherwise its random part (grid-f: the inner
// traps; grid-p: the passages and the start) is drawn again. On grid-f the goal and the start
// are drawn again after 1,000 failed trap layouts, since some pairs no layout can solve (a
// knight on the centre cell of a 5x5 map).
// Redraws are counted so their effect on the trap rate can be measured.
// Thread safety: one MapGenerator per thread.
#ifndef RILO_ENV_MAP_GENERATOR_H_
#define RILO_ENV_MAP_GENERATOR_H_

#include <cstdint>
#include <vector>

#include "common/rng.h"
#include "env/grid_config.h"
#include "env/grid_map.h"

namespace rilo::env {

// grid-f start cells of a map of `size` with the goal at cell `goal` (row * size + col, inside
// the border) under `rule` (env/grid_config.h), in row-major order. kPaper leaves the goal's
// cell out; kLeftTriangle, which ignores the goal, may hold it (the generator draws again).
std::vector<int> GridFStartCells(int size, StartCells rule, int goal);

// grid-p room r (0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right) of a map of `size`:
// the first cell, and the side of the square room.
struct Room {
  int row;
  int col;
  int side;
};
Room GridPRoom(int size, int room);
// The room holding a cell, or -1 for walls and passages.
int GridPRoomOf(int size, int row, int col);

class MapGenerator {
 public:
  // `config` must have passed ValidateGridConfig.
  explicit MapGenerator(const GridConfig& config);

  void Generate(Rng& rng, GridMap* map);

  // Layouts drawn again because the goal was out of reach.
  uint64_t redraws() const { return redraws_; }
  uint64_t maps() const { return maps_; }
  // grid-f: the cells an episode with its goal at `goal` may start on.
  const std::vector<int>& start_cells(int goal) const { return start_cells_[goal]; }

 private:
  void GenerateFull(Rng& rng, GridMap* map);
  void GeneratePartial(Rng& rng, GridMap* map);
  // Inner traps of grid-f: each inner cell a trap with probability trap_threshold_ / 65536.
  void DrawInnerTraps(Rng& rng, GridMap* map) const;

  GridConfig config_;
  uint32_t trap_threshold_;                    // trap probability in units of 2^-16
  std::vector<std::vector<int>> start_cells_;  // grid-f, by goal cell
  uint64_t redraws_ = 0;
  uint64_t maps_ = 0;
};

}  // namespace rilo::env

#endif  // RILO_ENV_MAP_GENERATOR_H_
