#include "env/doom/doom_config.h"

#include <array>
#include <cmath>

#include "common/error.h"
#include "env/doom/renderer.h"

namespace rilo::env::doom {
namespace {

constexpr Buttons kNone{};
constexpr Buttons kForward{true, false, false};
constexpr Buttons kLeft{false, true, false};
constexpr Buttons kRight{false, false, true};

constexpr std::array<Buttons, 4> kSingleActions{kNone, kForward, kLeft, kRight};
constexpr std::array<Buttons, 8> kMultiActions{
    kNone,
    kForward,
    kLeft,
    Buttons{true, true, false},
    kRight,
    Buttons{true, false, true},
    Buttons{false, true, true},
    Buttons{true, true, true},
};
constexpr std::array<Buttons, 4> kRightActions{kNone, kForward, kRight, Buttons{true, false, true}};

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

[[noreturn]] void Bad(const std::string& field, const std::string& value,
                      const std::string& accepted) {
  throw InputError("doom config: " + field + " = " + value + " is invalid; accepted: " + accepted);
}

void CheckRange(const char* field, int value, int low, int high) {
  if (value < low || value > high) {
    Bad(field, std::to_string(value), std::to_string(low) + " to " + std::to_string(high));
  }
}

}  // namespace

std::string_view ActionSpaceName(ActionSpace space) {
  switch (space) {
    case ActionSpace::kSingle:
      return "single";
    case ActionSpace::kMulti:
      return "multi";
    case ActionSpace::kRight:
      return "right";
  }
  return "?";
}

const std::vector<std::string>& ActionSpaceNames() {
  static const std::vector<std::string> names{"single", "multi", "right"};
  return names;
}

ActionSpace ParseActionSpace(std::string_view name) {
  for (ActionSpace space : {ActionSpace::kSingle, ActionSpace::kMulti, ActionSpace::kRight}) {
    if (name == ActionSpaceName(space)) return space;
  }
  throw InputError("unknown action space '" + std::string(name) +
                   "'; accepted: " + Joined(ActionSpaceNames()));
}

std::span<const Buttons> ActionButtons(ActionSpace space) {
  switch (space) {
    case ActionSpace::kSingle:
      return kSingleActions;
    case ActionSpace::kMulti:
      return kMultiActions;
    case ActionSpace::kRight:
      return kRightActions;
  }
  return kSingleActions;
}

std::string ButtonsName(const Buttons& buttons) {
  std::string name;
  if (buttons.forward) name = "forward";
  if (buttons.turn_left) name += (name.empty() ? "" : "+") + std::string("turn-left");
  if (buttons.turn_right) name += (name.empty() ? "" : "+") + std::string("turn-right");
  return name.empty() ? "no-op" : name;
}

std::string_view SpawnRuleName(SpawnRule rule) {
  switch (rule) {
    case SpawnRule::kDense:
      return "dense";
    case SpawnRule::kSparse:
      return "sparse";
    case SpawnRule::kVerySparse:
      return "very-sparse";
  }
  return "?";
}

const std::vector<std::string>& SpawnRuleNames() {
  static const std::vector<std::string> names{"dense", "sparse", "very-sparse"};
  return names;
}

SpawnRule ParseSpawnRule(std::string_view name) {
  for (SpawnRule rule : {SpawnRule::kDense, SpawnRule::kSparse, SpawnRule::kVerySparse}) {
    if (name == SpawnRuleName(rule)) return rule;
  }
  throw InputError("unknown spawn '" + std::string(name) +
                   "'; accepted: " + Joined(SpawnRuleNames()));
}

void ValidateDoomConfig(const DoomConfig& config) {
  if (!(std::isfinite(config.dense_scale) && config.dense_scale > 0.0)) {
    Bad("dense_scale", std::to_string(config.dense_scale), "a number above 0");
  }
  CheckRange("action_repeat", config.action_repeat, 1, kTicsPerSecond);
  CheckRange("timeout_tics", config.timeout_tics, 1, 100000);
  CheckRange("frame_width", config.frame_width, kMinFrameSide, kMaxFrameSide);
  CheckRange("frame_height", config.frame_height, kMinFrameSide, kMaxFrameSide);
  CheckRange("frame_stack", config.frame_stack, 1, 8);
}

int MaxActions(const DoomConfig& config) {
  return (config.timeout_tics + config.action_repeat - 1) / config.action_repeat;
}

}  // namespace rilo::env::doom
