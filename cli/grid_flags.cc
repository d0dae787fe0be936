#include "cli/commands.h"
#include "cli/number_flags.h"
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

}  // namespace rilo::cli
