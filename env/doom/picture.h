// Pictures of doom-myway for people: the first-person frame enlarged beside a top-down map of
// the level (rooms tinted with their wall colour, walls black, the vest green, the sparse and
// very sparse spawns ringed) with the player and the rays of its view cone drawn to the walls
// they meet, so that what the agent sees can be checked against where it stands.
// Thread safety: pure functions (the renderer passed in is used by the caller's thread).
#ifndef RILO_ENV_DOOM_PICTURE_H_
#define RILO_ENV_DOOM_PICTURE_H_

#include <span>

#include "common/png.h"
#include "env/doom/level.h"
#include "env/doom/renderer.h"

namespace rilo::env::doom {

// The top-down map at `scale` pixels per map unit, with the player at `pose` and the view
// cone of `renderer` (which this call renders from `pose`).
RgbImage DrawTopDown(const Level& level, const Pose& pose, Renderer& renderer,
                     double scale = 1.0 / 3);

// The frame of `renderer` at `pose`, each pixel `zoom` x `zoom`, beside the top-down map.
RgbImage DrawView(const Level& level, const Pose& pose, Renderer& renderer, int zoom = 2);

// An episode for people to watch: the top-down map with the path walked (red) above the
// frames of every `every`-th state and the last, in rows of `per_row`, left to right.
RgbImage DrawEpisode(const Level& level, std::span<const Pose> poses, Renderer& renderer,
                     int every = 8, int per_row = 6);

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_PICTURE_H_
