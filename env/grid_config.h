// Settings of a grid world. The defaults are the paper's (appendix A); every field is checked
// by ValidateGridConfig, whose messages name the field, the bad value and what is accepted.
// Thread safety: a value type.
#ifndef RILO_ENV_GRID_CONFIG_H_
#define RILO_ENV_GRID_CONFIG_H_

#include <string>
#include <string_view>
#include <vector>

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

enum class RewardKind {
  kSparse,  // +1 goal, -1 trap or timeout, 0 otherwise (the task's own reward)
  kDense,   // sparse plus distance shaping, for training experts (DenseRewardParams)
};

std::string_view RewardKindName(RewardKind kind);
RewardKind ParseRewardKind(std::string_view name);

// The dense reward of a non-terminal step is
//   -step_cost + distance_scale * (min(d, cap) - min(d', cap))
// with d, d' the planner's distance to the goal before and after the move under the agent's
// own move style (unreachable counts as cap). Goal, trap and timeout rewards stay +1/-1/-1.
// The cap keeps a move into a cut-off region from costing a huge penalty; the step cost
// keeps hopping between two safe cells from being free.
struct DenseRewardParams {
  float distance_scale = 0.1f;
  int distance_cap = 20;
  float step_cost = 0.01f;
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
  // grid-p: side of the square window the agent sees, odd.
  int view_size = 5;
  DenseRewardParams dense;
};

// Returns `config` with defaults filled in (max_actions); throws InputError on a bad field.
GridConfig ValidateGridConfig(GridConfig config);

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_CONFIG_H_
