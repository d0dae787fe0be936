#include "model/policy_snapshot.h"

#include <filesystem>

#include "common/checked_file.h"
#include "common/error.h"
#include "env/registry/env_settings.h"

namespace rilo::model {

PolicySnapshot MakeSnapshot(const env::EnvConfig& env, const PolicyNetworkConfig& network,
                            const PolicyUpdate& weights, uint64_t env_steps) {
  PolicySnapshot s;
  s.set_env(env::EnvName(env));
  s.set_move_style(env::MovesName(env));
  if (const env::GridConfig* grid = env::GridOf(env)) {
    s.set_grid_size(grid->size);
    s.set_max_actions(grid->max_actions);
    s.set_trap_probability(grid->trap_probability);
    s.set_start_cells(std::string(env::StartCellsName(grid->start_cells)));
    s.set_wall_rule(std::string(env::WallRuleName(grid->wall_rule)));
  } else {
    *s.mutable_doom() = env::DoomSettingsOf(*env::DoomOf(env));
    s.set_max_actions(env::MaxActionsOf(env));
  }
  s.set_encoder(network.encoder == Encoder::kPixels ? "pixels" : "residual");
  s.set_input_encoding(network.input == InputEncoding::kPlanes ? "planes" : "paper");
  s.set_conv_layers(network.conv_layers);
  s.set_channels(network.channels);
  s.set_norm_groups(network.norm_groups);
  s.set_head(network.head == HeadKind::kLstm ? "lstm" : "ff");
  s.set_hidden(network.hidden);
  *s.mutable_weights() = weights;
  s.set_env_steps(env_steps);
  return s;
}

void WriteSnapshot(const std::string& path, const PolicySnapshot& snapshot) {
  WriteCheckedFileAtomically(path, snapshot.SerializeAsString());
}

LoadedPolicy ReadSnapshot(const std::string& path) {
  std::string file = path;
  if (std::filesystem::is_directory(path))
    file = (std::filesystem::path(path) / "policy.pb").string();
  // Snapshots from before the checksum framing are bare PolicySnapshot messages, which open
  // with field 1 (env, a string): tag byte 0x0a.
  auto bare_snapshot = [](std::string_view b) { return !b.empty() && b[0] == '\x0a'; };
  std::string bytes;
  try {
    bytes = ReadCheckedFile(file, bare_snapshot);
  } catch (const InputError& e) {
    throw DataError(file + ": not a rilo policy snapshot, or a damaged one: " + e.what());
  }
  PolicySnapshot s;
  if (!s.ParseFromString(bytes)) {
    throw DataError(file + ": not a rilo policy snapshot");
  }
  LoadedPolicy p;
  try {
    if (s.env() == "doom-myway") {
      p.env = env::DoomConfigOf(s.doom(), s.move_style());
    } else {
      env::GridConfig grid;
      grid.kind = env::ParseGridKind(s.env());
      grid.moves = env::ParseMoveStyle(s.move_style());
      grid.size = s.grid_size();
      grid.max_actions = s.max_actions();
      grid.trap_probability = s.trap_probability();
      grid.start_cells = env::ParseStoredStartCells(s.start_cells());
      grid.wall_rule = env::ParseStoredWallRule(s.wall_rule());
      p.env = env::ValidateGridConfig(grid);
    }
    if (!s.encoder().empty() && s.encoder() != "residual" && s.encoder() != "pixels") {
      throw DataError("encoder '" + s.encoder() + "'; accepted: residual, pixels");
    }
    if (s.input_encoding() != "planes" && s.input_encoding() != "paper") {
      throw DataError("input_encoding '" + s.input_encoding() + "'; accepted: planes, paper");
    }
    if (s.head() != "ff" && s.head() != "lstm") {
      throw DataError("head '" + s.head() + "'; accepted: ff, lstm");
    }
    p.network.input =
        s.input_encoding() == "planes" ? InputEncoding::kPlanes : InputEncoding::kPaper;
    p.network.conv_layers = s.conv_layers();
    p.network.channels = s.channels();
    p.network.norm_groups = s.norm_groups();
    p.network.head = s.head() == "lstm" ? HeadKind::kLstm : HeadKind::kFeedForward;
    p.network.hidden = s.hidden();
    p.network.encoder = s.encoder() == "pixels" ? Encoder::kPixels : Encoder::kResidual;
  } catch (const InputError& e) {
    throw DataError(file + ": " + e.what());
  }
  p.weights = s.weights();
  p.env_steps = s.env_steps();
  return p;
}

}  // namespace rilo::model
