// Settings of the doom-myway environment and its action spaces (the paper's section 4.3:
// "single (agent has access to one button per time unit), multi (any number of buttons per
// time unit), right (as multi but excluding button turning left)"). Defaults follow the paper
// and Pathak et al. 2017 where they say (sparse spawn, action repeat 4, 2100-tic timeout, RGB
// 42x42); ValidateDoomConfig's messages name the field, the bad value and what is accepted.
// Thread safety: value types and constant tables.
#ifndef RILO_ENV_DOOM_DOOM_CONFIG_H_
#define RILO_ENV_DOOM_DOOM_CONFIG_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "env/doom/player.h"
#include "env/environment.h"

namespace rilo::env::doom {

enum class ActionSpace {
  kSingle,  // "single": no-op, forward, turn left, turn right
  kMulti,   // "multi": every set of the three buttons (8 actions)
  kRight,   // "right": every set without TURN_LEFT (4 actions)
};

std::string_view ActionSpaceName(ActionSpace space);
ActionSpace ParseActionSpace(std::string_view name);  // throws InputError
const std::vector<std::string>& ActionSpaceNames();
// The buttons of each action, by action index. single: no-op, forward, left, right; multi and
// right: bit 0 forward, bit 1 left, bit 2 right, in increasing order of the set's bits.
std::span<const Buttons> ActionButtons(ActionSpace space);
// "no-op", "forward", "turn-left", "forward+turn-right", ...
std::string ButtonsName(const Buttons& buttons);

enum class SpawnRule {
  kDense,       // "dense": one of the 17 spots, uniformly, facing anywhere (the expert's)
  kSparse,      // "sparse": tid 10 in the far west room, facing 0 to 3.6 degrees (the paper's)
  kVerySparse,  // "very-sparse": tid 15 in the dead end, facing 176.4 to 183.6 degrees
};

std::string_view SpawnRuleName(SpawnRule rule);
SpawnRule ParseSpawnRule(std::string_view name);  // throws InputError
const std::vector<std::string>& SpawnRuleNames();

struct DoomConfig {
  ActionSpace actions = ActionSpace::kSingle;
  SpawnRule spawn = SpawnRule::kSparse;
  // sparse: +1 at the vest, 0 otherwise (the living reward of -0.0001 per tic is left out,
  // as Pathak clipped it). dense: plus (d_before - d_after) / dense_scale per step, d the
  // geodesic distance to the vest (distance_field.h).
  RewardKind reward = RewardKind::kSparse;
  // Geodesic map units worth +1 of shaping: about 0.3 an action at top speed, the sparse
  // spawn's walk of 1283 units worth 12.8. At 1000 (0.03 an action) an A3C loss on raw
  // advantages left the expert's policy uniform (docs/learning.md, "Windows along long
  // episodes").
  double dense_scale = 100.0;
  int action_repeat = 4;    // tics per action, 1 to 35
  int timeout_tics = 2100;  // the episode ends at this tic (ViZDoom's default), 1 to 100000
  int frame_width = 42;     // the observation's frame, kMinFrameSide to kMaxFrameSide
  int frame_height = 42;
  bool grey = false;    // luma instead of RGB (Pathak's choice; the paper used RGB)
  int frame_stack = 1;  // frames per observation, newest last, 1 to 8 (Pathak: 4)
};

// Throws InputError: "doom config: <field> = <value> is invalid; accepted: <range>".
void ValidateDoomConfig(const DoomConfig& config);

// Agent steps per episode: timeout_tics / action_repeat, rounded up.
int MaxActions(const DoomConfig& config);

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_DOOM_CONFIG_H_
