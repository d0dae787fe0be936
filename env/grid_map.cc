#include "env/grid_map.h"

#include "common/error.h"

namespace rilo::env {

Bitboard GridMap::FreeCells() const {
  Bitboard free;
  const BitRow mask = RowMask(width);
  for (int r = 0; r < height; ++r) free.rows[r] = static_cast<BitRow>(mask & ~traps.rows[r]);
  return free;
}

std::string EncodeCells(const GridMap& map) {
  std::string cells(static_cast<size_t>(map.width * map.height),
                    static_cast<char>(CellCode::kEmpty));
  for (int r = 0; r < map.height; ++r) {
    for (int c = 0; c < map.width; ++c) {
      if (map.traps.Test(r, c)) cells[map.Cell(r, c)] = static_cast<char>(CellCode::kTrap);
    }
  }
  cells[map.goal] = static_cast<char>(CellCode::kGoal);
  return cells;
}

GridMap DecodeCells(int width, int height, std::string_view cells) {
  if (width < 1 || width > kMaxSide || height < 1 || height > kMaxSide) {
    throw InputError("grid layout " + std::to_string(width) + "x" + std::to_string(height) +
                     " is out of range; accepted: 1 to " + std::to_string(kMaxSide) + " per side");
  }
  if (cells.size() != static_cast<size_t>(width * height)) {
    throw InputError("grid layout " + std::to_string(width) + "x" + std::to_string(height) +
                     " needs " + std::to_string(width * height) + " cell bytes, got " +
                     std::to_string(cells.size()));
  }
  GridMap map;
  map.width = width;
  map.height = height;
  for (int i = 0; i < width * height; ++i) {
    const auto code = static_cast<unsigned char>(cells[i]);
    if (code == static_cast<unsigned char>(CellCode::kTrap)) {
      map.traps.Set(i / width, i % width);
    } else if (code == static_cast<unsigned char>(CellCode::kGoal)) {
      if (map.goal >= 0) throw InputError("grid layout has more than one goal");
      map.goal = i;
    } else if (code != static_cast<unsigned char>(CellCode::kEmpty)) {
      throw InputError("grid layout cell " + std::to_string(i) + " has unknown code " +
                       std::to_string(code) + "; accepted: 0 empty, 1 trap, 2 goal");
    }
  }
  if (map.goal < 0) throw InputError("grid layout has no goal");
  return map;
}

}  // namespace rilo::env
