// One grid world map: its size, traps and walls, goal, and the agent's start cell. Produced
// by the generators (map_generator.h), stepped by GridWorld, searched by the planner, and
// stored in logs as one byte per cell. Thread safety: a value type.
#ifndef RILO_ENV_GRID_MAP_H_
#define RILO_ENV_GRID_MAP_H_

#include <string>
#include <string_view>

#include "env/bitboard.h"

namespace rilo::env {

// The paper's observation encoding (appendix B).
inline constexpr float kGoalValue = 3.0f;
inline constexpr float kAgentValue = 2.0f;
inline constexpr float kTrapValue = -1.0f;  // traps, walls, and cells beyond the grid
inline constexpr float kEmptyValue = 0.0f;

// Cell codes of the log format (GridLayout.cells in proto/rilo/trajectory.proto).
enum class CellCode : unsigned char { kEmpty = 0, kTrap = 1, kGoal = 2 };

struct GridMap {
  int width = 0;
  int height = 0;
  Bitboard traps;  // traps and walls, border included
  int goal = -1;   // cell index row * width + col
  int start = -1;  // agent cell at reset

  int Cell(int row, int col) const { return row * width + col; }
  int Row(int cell) const { return cell / width; }
  int Col(int cell) const { return cell % width; }
  bool InGrid(int row, int col) const {
    return row >= 0 && row < height && col >= 0 && col < width;
  }
  bool IsTrap(int cell) const { return traps.Test(Row(cell), Col(cell)); }
  // Cells an agent may stand on: in the grid and not a trap.
  Bitboard FreeCells() const;
};

// One byte per cell, row-major, CellCode values; the start cell is not encoded.
std::string EncodeCells(const GridMap& map);
// Inverse of EncodeCells (start = -1). Throws InputError when the size is out of range, the
// byte count does not match, a code is unknown, or there is not exactly one goal.
GridMap DecodeCells(int width, int height, std::string_view cells);

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_MAP_H_
