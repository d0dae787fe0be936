// Shortest paths on a grid map under a move style: breadth-first search over bitboards.
// It is the optimal expert for recording demos, the potential of the dense reward, and the
// yardstick for the best possible episode length. A path may only land on free cells; knight
// and 16-way moves jump over whatever lies between, except where MoveRules says that walls
// stop jumps (grid-p under WallRule::kPaper). Thread safety: functions are pure; a
// PlannerExpert is used by one thread.
#ifndef RILO_ENV_PLANNER_H_
#define RILO_ENV_PLANNER_H_

#include <array>
#include <bit>
#include <cstdint>
#include <limits>

#include "common/rng.h"
#include "env/bitboard.h"
#include "env/grid_config.h"
#include "env/grid_map.h"
#include "env/move_style.h"

namespace rilo::env {

// How an agent moves on a map: its move style, and whether a jump must find a way between its
// cell and the landing cell that avoids the traps and walls (env/grid_config.h, WallRule).
struct MoveRules {
  MoveStyle style = MoveStyle::kFourWay;
  bool walls_stop_jumps = false;
};
// The rules of `config`'s world: walls stop jumps on grid-p under WallRule::kPaper.
MoveRules MoveRulesOf(const GridConfig& config);

// A jump is a move two cells along some axis (knight and 16-way moves).
constexpr bool IsJump(Move m) { return m.drow * m.drow > 1 || m.dcol * m.dcol > 1; }

// The monotone paths of unit steps of a jump: each path's cells between its start and its
// landing, as offsets from the start; none for a move that is not a jump. A move (dr, dc) has
// C(|dr| + |dc|, |dr|) paths (3 for a knight's move, 1 for 16-way's (2, 0), 6 for its (2, 2)),
// each with |dr| + |dc| - 1 cells between.
struct JumpPaths {
  // count = 0: not a jump (no cells between).
  int count = 0;
  int between = 0;
  std::array<std::array<Move, 3>, 6> cells{};
};

constexpr JumpPaths PathsOf(Move m) {
  JumpPaths p;
  if (!IsJump(m)) return p;
  const int rows = m.drow < 0 ? -m.drow : m.drow;
  const int steps = rows + (m.dcol < 0 ? -m.dcol : m.dcol);
  p.between = steps - 1;
  // Each path is an order of its steps: bit i of `order` set means step i moves a row.
  for (unsigned order = 0; order < (1u << steps); ++order) {
    if (std::popcount(order) != rows) continue;
    Move at{0, 0};
    for (int i = 0; i + 1 < steps; ++i) {
      if (((order >> i) & 1u) != 0) {
        at.drow += m.drow > 0 ? 1 : -1;
      } else {
        at.dcol += m.dcol > 0 ? 1 : -1;
      }
      p.cells[p.count][i] = at;
    }
    ++p.count;
  }
  return p;
}

// True when one of `paths` (PathsOf a move) from (row, col) has all its cells between free:
// WayThrough for a single cell, without a board. True for a move with no paths.
bool HasFreeWalk(const GridMap& map, int row, int col, const JumpPaths& paths);

// The cells from which `m` has a way through free cells: some monotone path of unit (4-way)
// steps to the landing cell whose cells in between are all free (in the grid and not traps).
// Every cell when `m` is not a jump. The landing cell itself is not checked.
Bitboard WayThrough(const GridMap& map, Move m);

// For each action of `rules.style`, the cells it may be made from: WayThrough where walls stop
// jumps, every cell otherwise. Entries past the style's actions are empty.
using Ways = std::array<Bitboard, 16>;
Ways WaysOf(const GridMap& map, const MoveRules& rules);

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

void ComputeDistances(const GridMap& map, const MoveRules& rules, DistanceField* out);

// True when the agent can reach the goal from `from_cell` within `max_actions` actions,
// landing only on free cells and, where walls stop jumps, jumping only where a way through
// exists. Stops as soon as the goal is found; cheaper than ComputeDistances.
bool CanReachGoal(const GridMap& map, const MoveRules& rules, int from_cell,
                  int max_actions = std::numeric_limits<int>::max());

// The cell an action lands on, or -1 when it leaves the grid.
int LandingCell(const GridMap& map, MoveStyle style, int cell, int action);

// True when the action from `cell` is carried out: it lands on a free cell and may be made
// from `cell` (`ways`, WaysOf the map). Otherwise the episode ends as on a trap.
bool MoveSafe(const GridMap& map, MoveStyle style, const Ways& ways, int cell, int action);

// The optimal policy: from any cell, an action that lands one step closer to the goal, ties
// broken uniformly at random (seeded), so demos are optimal yet varied.
class PlannerExpert {
 public:
  PlannerExpert(const MoveRules& rules, uint64_t seed) : rules_(rules), rng_(seed) {}

  // Computes the distances of a new map; call once per episode before Act.
  void Plan(const GridMap& map);
  // An optimal action from `cell`. Where the goal is unreachable, an action that does not
  // end the episode if one exists, else action 0.
  int Act(int cell);
  const DistanceField& distances() const { return distances_; }
  MoveStyle style() const { return rules_.style; }
  const MoveRules& rules() const { return rules_; }

 private:
  MoveRules rules_;
  Rng rng_;
  GridMap map_;
  Ways ways_;
  DistanceField distances_;
};

}  // namespace rilo::env

#endif  // RILO_ENV_PLANNER_H_
