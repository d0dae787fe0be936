// Evaluated episodes as a plain-text table, for drawing paths and for evaluating other
// policies on the same maps (`rilo eval --paths-out F`, `--maps-from F`). One line per
// episode, tab-separated:
//   POLICY  EPISODE  OUTCOME  STEPS  WIDTH  HEIGHT  CELLS  POSITIONS
// CELLS is the map row by row, a digit per cell (0 free, 1 trap or wall, 2 the goal);
// POSITIONS the agent's cells (row * WIDTH + col), comma-separated, the start first. Lines
// starting with '#' are comments.
// Thread safety: free functions without shared state.
#ifndef RILO_ACTOR_EVALUATED_PATHS_H_
#define RILO_ACTOR_EVALUATED_PATHS_H_

#include <string>
#include <vector>

#include "actor/evaluation.h"
#include "env/grid_map.h"

namespace rilo::actor {

// The lines of `episodes`, labelled `policy` (no tab or newline in it; InputError otherwise).
std::string FormatPaths(const std::string& policy, const std::vector<EvaluatedEpisode>& episodes);

// The maps (start included) of the first policy's episodes in a table FormatPaths wrote, in
// episode order. Throws InputError naming the line for a damaged one, IoError when unreadable.
std::vector<env::GridMap> ReadPathsMaps(const std::string& path);

}  // namespace rilo::actor

#endif  // RILO_ACTOR_EVALUATED_PATHS_H_
