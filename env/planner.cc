#include "env/planner.h"

#include <algorithm>

#include "common/check.h"

namespace rilo::env {

Bitboard Expand(const Bitboard& from, MoveStyle style, int width, int height) {
  Bitboard out;
  for (const Move& m : Moves(style)) {
    const int r0 = std::max(0, -m.drow);
    const int r1 = std::min(height, height - m.drow);
    if (m.dcol >= 0) {
      for (int r = r0; r < r1; ++r) out.rows[r + m.drow] |= from.rows[r] << m.dcol;
    } else {
      for (int r = r0; r < r1; ++r) out.rows[r + m.drow] |= from.rows[r] >> -m.dcol;
    }
  }
  const uint32_t mask = RowMask(width);
  for (int r = 0; r < height; ++r) out.rows[r] &= mask;
  return out;
}

void ComputeDistances(const GridMap& map, MoveStyle style, DistanceField* out) {
  RILO_CHECK_GE(map.goal, 0);
  out->width = map.width;
  out->height = map.height;
  std::fill_n(out->steps.begin(), map.width * map.height, DistanceField::kUnreachable);
  const Bitboard free = map.FreeCells();
  Bitboard visited;
  visited.Set(map.Row(map.goal), map.Col(map.goal));
  Bitboard frontier = visited;
  out->steps[map.goal] = 0;
  // Every move set is closed under negation, so searching outward from the goal gives each
  // cell's distance to it.
  for (uint16_t d = 1; frontier.Any(map.height); ++d) {
    Bitboard next = Expand(frontier, style, map.width, map.height);
    for (int r = 0; r < map.height; ++r) {
      next.rows[r] &= free.rows[r] & ~visited.rows[r];
      visited.rows[r] |= next.rows[r];
      for (uint32_t bits = next.rows[r]; bits != 0; bits &= bits - 1) {
        out->steps[r * map.width + std::countr_zero(bits)] = d;
      }
    }
    frontier = next;
  }
}

bool CanReachGoal(const GridMap& map, MoveStyle style, int from_cell) {
  if (from_cell == map.goal) return true;
  if (map.IsTrap(from_cell)) return false;
  const Bitboard free = map.FreeCells();
  const int goal_row = map.Row(map.goal);
  const uint32_t goal_bit = uint32_t{1} << map.Col(map.goal);
  Bitboard visited;
  visited.Set(map.Row(from_cell), map.Col(from_cell));
  Bitboard frontier = visited;
  while (true) {
    Bitboard next = Expand(frontier, style, map.width, map.height);
    uint32_t any = 0;
    for (int r = 0; r < map.height; ++r) {
      next.rows[r] &= free.rows[r] & ~visited.rows[r];
      visited.rows[r] |= next.rows[r];
      any |= next.rows[r];
    }
    if ((next.rows[goal_row] & goal_bit) != 0) return true;
    if (any == 0) return false;
    frontier = next;
  }
}

int LandingCell(const GridMap& map, MoveStyle style, int cell, int action) {
  const Move m = Moves(style)[action];
  const int row = map.Row(cell) + m.drow;
  const int col = map.Col(cell) + m.dcol;
  return map.InGrid(row, col) ? map.Cell(row, col) : -1;
}

void PlannerExpert::Plan(const GridMap& map) {
  map_ = map;
  ComputeDistances(map_, style_, &distances_);
}

int PlannerExpert::Act(int cell) {
  RILO_CHECK_GT(map_.width, 0) << "PlannerExpert::Act before Plan";
  const int n = NumActions(style_);
  const uint16_t here = distances_.At(cell);
  int best[16];
  int num_best = 0;
  int safe[16];
  int num_safe = 0;
  for (int a = 0; a < n; ++a) {
    const int to = LandingCell(map_, style_, cell, a);
    if (to < 0 || map_.IsTrap(to)) continue;
    safe[num_safe++] = a;
    if (here != DistanceField::kUnreachable && distances_.At(to) + 1 == here) best[num_best++] = a;
  }
  if (num_best > 0) return best[rng_.Uniform(static_cast<uint32_t>(num_best))];
  if (num_safe > 0) return safe[rng_.Uniform(static_cast<uint32_t>(num_safe))];
  return 0;
}

}  // namespace rilo::env
