#include "env/grid_config.h"

#include "common/error.h"
#include "env/bitboard.h"

namespace rilo::env {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& value,
                      const std::string& accepted) {
  throw InputError("grid config: " + field + " = " + value + " is invalid; accepted: " + accepted);
}

}  // namespace

std::string_view GridKindName(GridKind kind) {
  return kind == GridKind::kFull ? "grid-f" : "grid-p";
}

const std::vector<std::string>& GridKindNames() {
  static const std::vector<std::string> names{"grid-f", "grid-p"};
  return names;
}

GridKind ParseGridKind(std::string_view name) {
  if (name == "grid-f") return GridKind::kFull;
  if (name == "grid-p") return GridKind::kPartial;
  throw InputError("unknown environment '" + std::string(name) + "'; accepted: grid-f, grid-p");
}

std::string_view StartCellsName(StartCells rule) {
  return rule == StartCells::kPaper ? "paper" : "left-triangle";
}

StartCells ParseStartCells(std::string_view name) {
  if (name == "paper") return StartCells::kPaper;
  if (name == "left-triangle") return StartCells::kLeftTriangle;
  throw InputError("unknown start cells '" + std::string(name) +
                   "'; accepted: paper, left-triangle");
}

StartCells ParseStoredStartCells(std::string_view name) {
  return name.empty() ? StartCells::kLeftTriangle : ParseStartCells(name);
}

const std::vector<std::string>& StartCellsNames() {
  static const std::vector<std::string> names = {"paper", "left-triangle"};
  return names;
}

std::string_view WallRuleName(WallRule rule) {
  return rule == WallRule::kPaper ? "paper" : "over-walls";
}

WallRule ParseWallRule(std::string_view name) {
  if (name == "paper") return WallRule::kPaper;
  if (name == "over-walls") return WallRule::kOverWalls;
  throw InputError("unknown wall rule '" + std::string(name) + "'; accepted: paper, over-walls");
}

WallRule ParseStoredWallRule(std::string_view name) {
  return name.empty() ? WallRule::kOverWalls : ParseWallRule(name);
}

const std::vector<std::string>& WallRuleNames() {
  static const std::vector<std::string> names = {"paper", "over-walls"};
  return names;
}

GridConfig ValidateGridConfig(GridConfig config) {
  if (config.kind == GridKind::kFull) {
    if (config.size < 5 || config.size > kMaxSide) {
      Bad("size", std::to_string(config.size), "5 to " + std::to_string(kMaxSide) + " for grid-f");
    }
  } else {
    if (config.size < 7 || config.size > kMaxSide - 1 || config.size % 2 == 0) {
      Bad("size", std::to_string(config.size),
          "odd, 7 to " + std::to_string(kMaxSide - 1) + " for grid-p");
    }
    if (config.view_size < 1 || config.view_size % 2 == 0 || config.view_size > config.size) {
      Bad("view_size", std::to_string(config.view_size), "odd, 1 to size");
    }
  }
  if (config.max_actions == 0) config.max_actions = config.kind == GridKind::kFull ? 25 : 50;
  if (config.max_actions < 1 || config.max_actions > 10000) {
    Bad("max_actions", std::to_string(config.max_actions), "1 to 10000, or 0 for the default");
  }
  if (!(config.trap_probability >= 0.0 && config.trap_probability <= 0.9)) {
    Bad("trap_probability", std::to_string(config.trap_probability), "0 to 0.9");
  }
  const DenseRewardParams& d = config.dense;
  if (!(d.distance_scale >= 0.0f && d.distance_scale <= 1.0f)) {
    Bad("dense.distance_scale", std::to_string(d.distance_scale), "0 to 1");
  }
  if (d.distance_cap < 1 || d.distance_cap > 1000) {
    Bad("dense.distance_cap", std::to_string(d.distance_cap), "1 to 1000");
  }
  if (!(d.step_cost >= 0.0f && d.step_cost <= 1.0f)) {
    Bad("dense.step_cost", std::to_string(d.step_cost), "0 to 1");
  }
  if (!(d.potential_discount > 0.0f && d.potential_discount <= 1.0f)) {
    Bad("dense.potential_discount", std::to_string(d.potential_discount), "(0, 1]");
  }
  return config;
}

}  // namespace rilo::env
