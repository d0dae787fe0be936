// Shortest paths on a grid map under a move style: breadth-first search over bitboards.
// It is the optimal expert for recording demos, the potential of the dense reward, and the
// yardstick for the best possible episode length. A path may only land on free cells; knight
// and 16-way moves jump over whatever lies between. Thread safety: functions are pure; a
// PlannerExpert is used by one thread.
#ifndef RILO_ENV_PLANNER_H_
#define RILO_ENV_PLANNER_H_

#include <array>
#include <cstdint>
#include <limits>

#include "common/rng.h"
#include "env/bitboard.h"
#include "env/grid_map.h"
#include "env/move_style.h"

namespace rilo::env {

// Actions from each cell to the goal; kUnreachable where no path exists (traps included).
struct DistanceField {
  static constexpr uint16_t kUnreachable = 0xffff;
  int width = 0;
  int height = 0;
  std::array<uint16_t, kMaxCells> steps;

  uint16_t At(int cell) const { return steps[cell]; }
  bool Reachable(int cell) const { return steps[cell] != kUnreachable; }
};

// Every cell one move of `style` away from a cell of `from` (in-grid cells only; free or not).
Bitboard Expand(const Bitboard& from, MoveStyle style, int width, int height);

void ComputeDistances(const GridMap& map, MoveStyle style, DistanceField* out);

// True when the agent can reach the goal from `from_cell` within `max_actions` actions,
// landing only on free cells. Stops as soon as the goal is found; cheaper than
// ComputeDistances.
bool CanReachGoal(const GridMap& map, MoveStyle style, int from_cell,
                  int max_actions = std::numeric_limits<int>::max());

// The cell an action lands on, or -1 when it leaves the grid.
int LandingCell(const GridMap& map, MoveStyle style, int cell, int action);

// The optimal policy: from any cell, an action that lands one step closer to the goal, ties
// broken uniformly at random (seeded), so demos are optimal yet varied.
class PlannerExpert {
 public:
  PlannerExpert(MoveStyle style, uint64_t seed) : style_(style), rng_(seed) {}

  // Computes the distances of a new map; call once per episode before Act.
  void Plan(const GridMap& map);
  // An optimal action from `cell`. Where the goal is unreachable, an action that does not
  // end the episode if one exists, else action 0.
  int Act(int cell);
  const DistanceField& distances() const { return distances_; }
  MoveStyle style() const { return style_; }

 private:
  MoveStyle style_;
  Rng rng_;
  GridMap map_;
  DistanceField distances_;
};

}  // namespace rilo::env

#endif  // RILO_ENV_PLANNER_H_
