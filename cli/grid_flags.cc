#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/error.h"
#include "env/grid_config.h"
#include "env/move_style.h"

namespace rilo::cli {

void AddGridFlags(CLI::App* command, GridFlags* flags, const std::vector<std::string>& other_envs) {
  std::vector<std::string> envs = env::GridKindNames();
  envs.insert(envs.end(), other_envs.begin(), other_envs.end());
  flags->options.push_back(command->add_option("--env", flags->env, "environment")
                               ->check(CLI::IsMember(envs))
                               ->capture_default_str());
  flags->options.push_back(command->add_option("--moves", flags->moves, "move style of the agent")
                               ->check(CLI::IsMember(env::MoveStyleNames()))
                               ->capture_default_str());
  flags->options.push_back(
      command->add_option("--size", flags->size, "side of the square map, border included")
          ->check(IntegerIn(1, 1000))
          ->capture_default_str());
  flags->options.push_back(
      command
          ->add_option("--start-cells", flags->start_cells,
                       "grid-f start cells: paper (the triangle of the three inner corners "
                       "away from the goal) or left-triangle (rilo's first reading)")
          ->check(CLI::IsMember(env::StartCellsNames()))
          ->capture_default_str());
  flags->options.push_back(
      command
          ->add_option("--wall-rule", flags->wall_rule,
                       "grid-p: paper (a knight or 16-way jump needs a way between that avoids "
                       "the walls) or over-walls (only the landing counts: rilo's first reading)")
          ->check(CLI::IsMember(env::WallRuleNames()))
          ->capture_default_str());
}

env::GridConfig GridConfigOf(const GridFlags& flags) {
  env::GridConfig config;
  config.kind = env::ParseGridKind(flags.env);
  config.moves = env::ParseMoveStyle(flags.moves);
  config.size = flags.size;
  config.start_cells = env::ParseStartCells(flags.start_cells);
  config.wall_rule = env::ParseWallRule(flags.wall_rule);
  return config;
}

void AddDoomFlags(CLI::App* command, DoomFlags* flags) {
  flags->options.push_back(
      command->add_option("--spawn", flags->spawn, "doom-myway: where the player starts")
          ->check(CLI::IsMember(env::doom::SpawnRuleNames()))
          ->capture_default_str());
  flags->options.push_back(command
                               ->add_option("--actions", flags->actions,
                                            "doom-myway: the action space (single, multi, right)")
                               ->check(CLI::IsMember(env::doom::ActionSpaceNames()))
                               ->capture_default_str());
}

void RequireFlagsOfOneEnv(const GridFlags& grid, const DoomFlags& doom) {
  const bool is_doom = grid.env == kDoomEnv;
  std::string wrong;
  // grid.options[0] is --env itself.
  for (size_t i = is_doom ? 1 : 0; i < (is_doom ? grid.options.size() : 0); ++i) {
    if (grid.options[i]->count() > 0)
      wrong += (wrong.empty() ? "" : ", ") + grid.options[i]->get_name();
  }
  for (const CLI::Option* o : is_doom ? std::vector<CLI::Option*>{} : doom.options) {
    if (o->count() > 0) wrong += (wrong.empty() ? "" : ", ") + o->get_name();
  }
  if (!wrong.empty()) {
    throw InputError(wrong + (is_doom ? " set grid settings; doom-myway takes --spawn and --actions"
                                      : " set doom-myway settings; " + grid.env +
                                            " takes --moves, --size, --start-cells, --wall-rule"));
  }
}

env::doom::DoomConfig DoomConfigOf(const DoomFlags& flags) {
  env::doom::DoomConfig config;
  config.spawn = env::doom::ParseSpawnRule(flags.spawn);
  config.actions = env::doom::ParseActionSpace(flags.actions);
  return config;
}

}  // namespace rilo::cli
