#include "env/render.h"

#include <algorithm>
#include <cstdlib>

namespace rilo::env {
namespace {

enum class Shade { kEmpty, kTrap, kGoal, kAgent, kStart, kView };

Shade ShadeOf(const GridWorld& world, int row, int col) {
  const GridMap& map = world.map();
  const int cell = map.Cell(row, col);
  if (cell == world.agent()) return Shade::kAgent;
  if (cell == map.goal) return Shade::kGoal;
  if (map.traps.Test(row, col)) return Shade::kTrap;
  if (world.config().kind == GridKind::kFull) {
    const auto& starts = world.generator().start_cells(map.goal);
    if (std::find(starts.begin(), starts.end(), cell) != starts.end()) return Shade::kStart;
  } else {
    const int half = world.config().view_size / 2;
    if (std::abs(row - map.Row(world.agent())) <= half &&
        std::abs(col - map.Col(world.agent())) <= half) {
      return Shade::kView;
    }
  }
  return Shade::kEmpty;
}

}  // namespace

std::string RenderText(const GridWorld& world) {
  static constexpr char kChars[] = {'.', '#', 'G', 'A', 's', 'v'};
  const GridMap& map = world.map();
  std::string out;
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (c > 0) out.push_back(' ');
      out.push_back(kChars[static_cast<int>(ShadeOf(world, r, c))]);
    }
    out.push_back('\n');
  }
  return out;
}

RgbImage RenderImage(const GridWorld& world, int cell_pixels) {
  static constexpr uint32_t kColours[] = {0xffffff, 0x808080, 0x1f4fd8,
                                          0xd81f1f, 0xc8ecc8, 0xfff3b0};
  const GridMap& map = world.map();
  RgbImage image(map.width * cell_pixels + 1, map.height * cell_pixels + 1);
  image.Fill(0, 0, image.width, image.height, 0x404040);  // grid lines
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      const uint32_t colour = kColours[static_cast<int>(ShadeOf(world, r, c))];
      image.Fill(c * cell_pixels + 1, r * cell_pixels + 1, (c + 1) * cell_pixels,
                 (r + 1) * cell_pixels, colour);
    }
  }
  return image;
}

}  // namespace rilo::env
