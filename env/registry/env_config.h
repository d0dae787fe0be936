// Which environment a run, a log or a policy is of, and what the roles ask of one without
// knowing which: its name and move names, its observation spec, its action count and limit,
// an instance, and its observation codec. Adding an environment adds a case here and in
// nothing that acts or learns. Thread safety: value types and pure functions.
#ifndef RILO_ENV_REGISTRY_ENV_CONFIG_H_
#define RILO_ENV_REGISTRY_ENV_CONFIG_H_

#include <memory>
#include <string>
#include <variant>

#include "env/doom/doom_config.h"
#include "env/environment.h"
#include "env/grid_config.h"
#include "env/observation_codec.h"

namespace rilo::env {

struct EnvConfig {
  EnvConfig() = default;
  // Implicit on purpose: a grid's or doom-myway's settings are an EnvConfig.
  EnvConfig(const GridConfig& grid) : settings(grid) {}        // NOLINT(runtime/explicit)
  EnvConfig(const doom::DoomConfig& doom) : settings(doom) {}  // NOLINT(runtime/explicit)
  std::variant<GridConfig, doom::DoomConfig> settings;
};

// The settings of one kind; null when the config is of the other.
const GridConfig* GridOf(const EnvConfig& config);
const doom::DoomConfig* DoomOf(const EnvConfig& config);

// "grid-f", "grid-p", "doom-myway".
std::string EnvName(const EnvConfig& config);
// The learner's move style (grids) or action space (doom-myway): "4-way", "single", ...
std::string MovesName(const EnvConfig& config);

// For people: "grid-f, 4-way moves, 13x13" or "doom-myway, single actions, sparse spawn".
std::string EnvDescription(const EnvConfig& config);

// Checks the settings (throws InputError naming the field) and returns them with defaults
// resolved (a grid's max_actions 0 becomes the paper's limit).
EnvConfig ValidateEnvConfig(const EnvConfig& config);

// The same settings paying `reward` (evaluation plays the task's own, sparse).
EnvConfig WithReward(const EnvConfig& config, RewardKind reward);
// The same doom-myway settings with the player starting at `spawn` (a policy evaluated or
// recorded away from its own spawn). Throws InputError for a grid's, naming its env.
EnvConfig WithSpawn(const EnvConfig& config, doom::SpawnRule spawn);

// Of a validated config.
ObservationSpec ObservationSpecOf(const EnvConfig& config);
int NumActionsOf(const EnvConfig& config);
int MaxActionsOf(const EnvConfig& config);
std::unique_ptr<Environment> MakeEnvironment(const EnvConfig& config, uint64_t seed);
std::unique_ptr<ObservationCodec> MakeObservationCodec(const EnvConfig& config);

}  // namespace rilo::env

#endif  // RILO_ENV_REGISTRY_ENV_CONFIG_H_
