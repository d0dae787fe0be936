#include "cli/commands.h"
#include "cli/number_flags.h"
#include "env/grid_config.h"
#include "env/move_style.h"

namespace rilo::cli {

void AddGridFlags(CLI::App* command, GridFlags* flags) {
  flags->options.push_back(command->add_option("--env", flags->env, "environment")
                               ->check(CLI::IsMember(env::GridKindNames()))
                               ->capture_default_str());
  flags->options.push_back(command->add_option("--moves", flags->moves, "move style of the agent")
                               ->check(CLI::IsMember(env::MoveStyleNames()))
                               ->capture_default_str());
  flags->options.push_back(
      command->add_option("--size", flags->size, "side of the square map, border included")
          ->check(IntegerIn(1, 1000))
          ->capture_default_str());
}

}  // namespace rilo::cli
