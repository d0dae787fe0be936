// rilo env show: draw one map of an environment as text, and optionally as a PNG.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/file_util.h"
#include "env/grid_world.h"
#include "env/planner.h"
#include "env/render.h"

namespace rilo::cli {
namespace {

struct EnvShowFlags {
  GridFlags grid;
  uint64_t seed = 1;
  std::string png;
};

void RunEnvShow(const EnvShowFlags& flags) {
  const env::GridConfig config = GridConfigOf(flags.grid);
  env::GridWorld world(config, flags.seed);
  world.Reset();
  env::DistanceField distances;
  env::ComputeDistances(world.map(), env::MoveRulesOf(world.config()), &distances);
  const env::GridMap& map = world.map();
  const std::string rule = config.kind == env::GridKind::kFull
                               ? flags.grid.start_cells + " start cells"
                               : "wall rule " + flags.grid.wall_rule;
  std::printf("%s, %s moves, %dx%d, %s, seed %llu\n", flags.grid.env.c_str(),
              flags.grid.moves.c_str(), map.width, map.height, rule.c_str(),
              static_cast<unsigned long long>(flags.seed));
  std::fputs(env::RenderText(world).c_str(), stdout);
  std::printf("legend: A agent, G goal, # trap or wall, %s, . empty\n",
              config.kind == env::GridKind::kFull ? "s other start cells" : "v the agent's view");
  std::printf(
      "agent (row %d, col %d), goal (row %d, col %d), %d traps and walls (%d on the border), "
      "shortest path %d actions (limit %d)\n",
      map.Row(world.agent()), map.Col(world.agent()), map.Row(map.goal), map.Col(map.goal),
      map.traps.Count(), 2 * (map.width + map.height) - 4, distances.At(world.agent()),
      world.max_actions());
  if (!flags.png.empty()) {
    const RgbImage image = env::RenderImage(world);
    WriteStringToFile(flags.png, EncodePng(image));
    std::printf("wrote %s (%dx%d px)\n", flags.png.c_str(), image.width, image.height);
  }
}

}  // namespace

void AddEnvCommand(CLI::App& app) {
  CLI::App* env_cmd = app.add_subcommand("env", "inspect the environments");
  env_cmd->require_subcommand(1);
  CLI::App* show = env_cmd->add_subcommand("show", "draw the first map a seed gives");
  auto flags = std::make_shared<EnvShowFlags>();
  AddGridFlags(show, &flags->grid);
  show->add_option("--seed", flags->seed, "random seed of the map")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  show->add_option("--png", flags->png, "also write the map as a PNG picture to this file");
  show->callback([flags] { RunEnvShow(*flags); });
}

}  // namespace rilo::cli
