// Pictures of a grid world's current state: text for terminals, RGB images for files. The
// colours follow the paper's figure: goal blue, agent red, traps grey; grid-f start cells are
// tinted green, grid-p's view window yellow. Thread-safe: pure functions.
#ifndef RILO_ENV_RENDER_H_
#define RILO_ENV_RENDER_H_

#include <string>

#include "common/png.h"
#include "env/grid_world.h"

namespace rilo::env {

// One line per row: '#' trap or wall, 'G' goal, 'A' agent, 's' another possible start cell
// (grid-f), 'v' a cell in the agent's view (grid-p), '.' empty.
std::string RenderText(const GridWorld& world);

RgbImage RenderImage(const GridWorld& world, int cell_pixels = 24);

}  // namespace rilo::env

#endif  // RILO_ENV_RENDER_H_
