// Settings of a grid world. The defaults are the paper's (appendix A); every field is checked
// by ValidateGridConfig, whose messages name the field, the bad value and what is accepted.
// Thread safety: a value type.
#ifndef RILO_ENV_GRID_CONFIG_H_
#define RILO_ENV_GRID_CONFIG_H_

#include <string>
#include <string_view>
#include <vector>

#include "env/environment.h"
#include "env/move_style.h"

namespace rilo::env {

enum class GridKind {
  kFull,     // "grid-f": fully observable, border traps plus random inner traps
  kPartial,  // "grid-p": four rooms behind trap walls, a 5x5 view around the agent
};

std::string_view GridKindName(GridKind kind);
// Throws InputError naming the value and the accepted names.
GridKind ParseGridKind(std::string_view name);
const std::vector<std::string>& GridKindNames();

// Where a grid-f episode may start (appendix A: "one of the locations covered by a triangle
// made out of the three left corners (a total of 30 possible initial locations per goal
// position - dashed lines)"). Both are drawn uniformly; neither includes the goal's cell.
enum class StartCells {
  // "paper": "left" read as "remaining". Of the inner square's four corners, drop the one
  // nearest the goal; the start is on the edges of the triangle the other three make (two
  // sides of the square and a diagonal: 3 (size - 2) - 3 cells, 30 on 13x13). A goal on the
  // middle row counts as nearest the top corners, on the middle column as nearest the left.
  kPaper,
  // "left-triangle": rilo's first reading, a fixed filled triangle over the left side that
  // ignores the goal (inner cells with col <= min(row, size - 3 - row), counted from the
  // inner square's top-left: 36 on 13x13). Runs and policies from before the setting existed
  // used it.
  kLeftTriangle,
};

std::string_view StartCellsName(StartCells rule);
// Throws InputError naming the value and the accepted names.
StartCells ParseStartCells(std::string_view name);
// As ParseStartCells, for a stored config, policy or log: "" (written before the setting
// existed) is kLeftTriangle, the rule those were made under.
StartCells ParseStoredStartCells(std::string_view name);
const std::vector<std::string>& StartCellsNames();

// What grid-p's jumps (knight and 16-way moves) pass. On grid-f every jump passes over traps
// (the paper's footnote: knight and 16-way "can jump over traps in F map").
enum class WallRule {
  // "paper": a jump passes the cells of its path. It is carried out when at least one
  // monotone path of unit (4-way) steps from its cell to the landing cell avoids the walls
  // (for 16-way's straight two-cell moves, the one cell between); otherwise the agent steps
  // on a wall, which ends the episode as a trap does. King and 4-way moves pass no cell.
  kPaper,
  // "over-walls": only the landing cell counts, as on grid-f: rilo's first reading. Runs,
  // policies and logs from before the setting existed used it.
  kOverWalls,
};

std::string_view WallRuleName(WallRule rule);
// Throws InputError naming the value and the accepted names.
WallRule ParseWallRule(std::string_view name);
// As ParseWallRule, for a stored config, policy or log: "" (written before the setting
// existed) is kOverWalls.
WallRule ParseStoredWallRule(std::string_view name);
const std::vector<std::string>& WallRuleNames();

// The dense reward of a non-terminal step is
//   -step_cost + distance_scale * (min(d, cap) - potential_discount * min(d', cap))
// with d, d' the planner's distance to the goal before and after the move under the agent's
// own move style (unreachable counts as cap). Goal, trap and timeout rewards stay +1/-1/-1.
// The cap keeps a move into a cut-off region from costing a huge penalty; the step cost
// keeps hopping between two safe cells from being free. potential_discount 1 is rilo's
// shaping (`distance`); the learner's gamma makes the distance term potential-based
// (`potential`, Ng et al. 1999): at gamma < 1 the plain form is that term plus a cost of
// distance_scale * (1 - gamma) * min(d', cap) a step (docs/learning.md, the king's discount).
struct DenseRewardParams {
  float distance_scale = 0.1f;
  int distance_cap = 20;
  float step_cost = 0.01f;
  float potential_discount = 1.0f;
};

struct GridConfig {
  GridKind kind = GridKind::kFull;
  MoveStyle moves = MoveStyle::kFourWay;
  RewardKind reward = RewardKind::kSparse;
  // Side of the square grid, border included (13 in the paper). grid-p needs an odd size of
  // at least 7 so that the cross of walls leaves four equal rooms.
  int size = 13;
  // Actions allowed per episode; 0 means the paper's limit for the kind: 25 (grid-f), 50
  // (grid-p).
  int max_actions = 0;
  // grid-f: chance that an inner cell other than goal and start is a trap (quantized to
  // 1/65536).
  double trap_probability = 0.15;
  // grid-f: where an episode may start.
  StartCells start_cells = StartCells::kPaper;
  // grid-p: whether its walls stop jumps.
  WallRule wall_rule = WallRule::kPaper;
  // grid-p: side of the square window the agent sees, odd.
  int view_size = 5;
  DenseRewardParams dense;
};

// Returns `config` with defaults filled in (max_actions); throws InputError on a bad field.
GridConfig ValidateGridConfig(GridConfig config);

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_CONFIG_H_
