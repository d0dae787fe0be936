#include "env/registry/env_config.h"

#include "common/error.h"
#include "env/doom/doom_observation.h"
#include "env/doom/doom_world.h"
#include "env/grid_observation.h"
#include "env/grid_observation_codec.h"
#include "env/grid_world.h"

namespace rilo::env {

const GridConfig* GridOf(const EnvConfig& config) {
  return std::get_if<GridConfig>(&config.settings);
}

const doom::DoomConfig* DoomOf(const EnvConfig& config) {
  return std::get_if<doom::DoomConfig>(&config.settings);
}

std::string EnvName(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return std::string(GridKindName(grid->kind));
  return "doom-myway";
}

std::string MovesName(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return std::string(MoveStyleName(grid->moves));
  return std::string(doom::ActionSpaceName(DoomOf(config)->actions));
}

std::string EnvDescription(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) {
    const std::string side = std::to_string(grid->size);
    return EnvName(config) + ", " + MovesName(config) + " moves, " + side + "x" + side;
  }
  return EnvName(config) + ", " + MovesName(config) + " actions, " +
         std::string(doom::SpawnRuleName(DoomOf(config)->spawn)) + " spawn";
}

EnvConfig ValidateEnvConfig(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return ValidateGridConfig(*grid);
  doom::ValidateDoomConfig(*DoomOf(config));
  return config;
}

EnvConfig WithReward(const EnvConfig& config, RewardKind reward) {
  EnvConfig out = config;
  std::visit([reward](auto& settings) { settings.reward = reward; }, out.settings);
  return out;
}

EnvConfig WithSpawn(const EnvConfig& config, doom::SpawnRule spawn) {
  const doom::DoomConfig* doom = DoomOf(config);
  if (doom == nullptr) {
    throw InputError("a spawn is doom-myway's; this config is " + EnvDescription(config));
  }
  doom::DoomConfig out = *doom;
  out.spawn = spawn;
  return out;
}

ObservationSpec ObservationSpecOf(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return GridObservationSpec(*grid);
  return doom::DoomObservationSpec(*DoomOf(config));
}

int NumActionsOf(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return NumActions(grid->moves);
  return static_cast<int>(doom::ActionButtons(DoomOf(config)->actions).size());
}

int MaxActionsOf(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) return ValidateGridConfig(*grid).max_actions;
  return doom::MaxActions(*DoomOf(config));
}

std::unique_ptr<Environment> MakeEnvironment(const EnvConfig& config, uint64_t seed) {
  if (const GridConfig* grid = GridOf(config)) return std::make_unique<GridWorld>(*grid, seed);
  return std::make_unique<doom::DoomWorld>(*DoomOf(config), seed);
}

std::unique_ptr<ObservationCodec> MakeObservationCodec(const EnvConfig& config) {
  if (const GridConfig* grid = GridOf(config)) {
    return std::make_unique<GridObservationCodec>(*grid);
  }
  return std::make_unique<doom::DoomObservationCodec>(*DoomOf(config));
}

}  // namespace rilo::env
