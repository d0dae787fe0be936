// doom-myway's settings in the wire formats (proto/rilo/doom_settings.proto), both ways, for
// what stores them: policy snapshots and trajectory logs' headers.
// Thread safety: pure functions.
#ifndef RILO_ENV_REGISTRY_ENV_SETTINGS_H_
#define RILO_ENV_REGISTRY_ENV_SETTINGS_H_

#include <string_view>

#include "env/doom/doom_config.h"
#include "rilo/doom_settings.pb.h"

namespace rilo::env {

DoomSettings DoomSettingsOf(const doom::DoomConfig& config);
// The config of stored settings and action space; throws InputError naming a bad field.
doom::DoomConfig DoomConfigOf(const DoomSettings& settings, std::string_view actions);

}  // namespace rilo::env

#endif  // RILO_ENV_REGISTRY_ENV_SETTINGS_H_
