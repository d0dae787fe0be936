// rilo env show: draw one map of an environment as text, and optionally as a PNG; for
// doom-myway, the player's spawn as text and optionally its view beside the top-down map.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "common/file_util.h"
#include "env/doom/distance_field.h"
#include "env/doom/doom_world.h"
#include "env/doom/geodesic_agent.h"
#include "env/doom/picture.h"
#include "env/grid_world.h"
#include "env/planner.h"
#include "env/render.h"

namespace rilo::cli {
namespace {

struct EnvShowFlags {
  GridFlags grid;
  uint64_t seed = 1;
  std::string png;
  DoomFlags doom;
  std::string episode_png;
  int width = 160;  // doom-myway: the picture's frame
  int height = 120;
};

void RunDoomShow(const EnvShowFlags& flags) {
  const env::doom::DoomConfig config = DoomConfigOf(flags.doom);
  env::doom::DoomWorld world(config, flags.seed);
  world.Reset();
  const env::doom::Level& level = world.level();
  const env::doom::Pose pose = world.pose();
  std::printf("%s, %s spawn, seed %llu\n", kDoomEnv, flags.doom.spawn.c_str(),
              static_cast<unsigned long long>(flags.seed));
  std::printf(
      "player at (%.1f, %.1f) facing %.1f deg, sector %d; vest at (%.0f, %.0f); geodesic distance "
      "to touching it %.0f units; limit %d actions of %d tics (%d tics)\n",
      pose.position.x(), pose.position.y(), pose.angle, level.SectorAt(pose.position),
      level.vest.x(), level.vest.y(), world.distances().At(pose.position), world.max_actions(),
      config.action_repeat, config.timeout_tics);
  if (!flags.png.empty()) {
    env::doom::Renderer renderer(level, flags.width, flags.height);
    const RgbImage image = env::doom::DrawView(level, pose, renderer);
    WriteStringToFile(flags.png, EncodePng(image));
    std::printf("wrote %s (%dx%d px: the %dx%d view, enlarged, beside the map)\n",
                flags.png.c_str(), image.width, image.height, flags.width, flags.height);
  }
  if (!flags.episode_png.empty()) {
    // The geodesic agent's episode from this spawn: what a person can watch until a trained
    // doom-myway policy can be drawn the same way.
    std::vector<env::doom::Pose> poses{pose};
    double walked = 0.0;
    env::StepResult r;
    while (!r.done()) {
      r = world.Step(env::doom::GeodesicAction(world));
      walked += (world.pose().position - poses.back().position).norm();
      poses.push_back(world.pose());
    }
    std::printf("geodesic agent (%s actions): %s after %d actions (%d tics), %.0f units walked\n",
                flags.doom.actions.c_str(), env::OutcomeName(r.outcome), world.steps(),
                world.tics(), walked);
    env::doom::Renderer renderer(level, flags.width, flags.height);
    const RgbImage image = env::doom::DrawEpisode(level, poses, renderer);
    WriteStringToFile(flags.episode_png, EncodePng(image));
    std::printf("wrote %s (%dx%d px: the path on the map, then every 8th frame and the last)\n",
                flags.episode_png.c_str(), image.width, image.height);
  }
}

void RunEnvShow(const EnvShowFlags& flags) {
  RequireFlagsOfOneEnv(flags.grid, flags.doom);
  if (flags.grid.env == kDoomEnv) {
    RunDoomShow(flags);
    return;
  }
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
  CLI::App* show = env_cmd->add_subcommand(
      "show", "draw the first map (grids) or spawn (doom-myway) a seed gives");
  auto flags = std::make_shared<EnvShowFlags>();
  AddGridFlags(show, &flags->grid, {kDoomEnv});
  show->add_option("--seed", flags->seed, "random seed of the map")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  show->add_option("--png", flags->png, "also write the map as a PNG picture to this file");
  AddDoomFlags(show, &flags->doom);
  show->add_option("--episode-png", flags->episode_png,
                   "doom-myway: also write the geodesic agent's episode from the spawn (path and "
                   "frames) as a PNG");
  show->add_option("--width", flags->width, "doom-myway: the picture's frame width")
      ->check(IntegerIn(env::doom::kMinFrameSide, env::doom::kMaxFrameSide))
      ->capture_default_str();
  show->add_option("--height", flags->height, "doom-myway: the picture's frame height")
      ->check(IntegerIn(env::doom::kMinFrameSide, env::doom::kMaxFrameSide))
      ->capture_default_str();
  show->callback([flags] { RunEnvShow(*flags); });
}

}  // namespace rilo::cli
