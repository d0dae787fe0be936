#include "env/planner.h"

#include <algorithm>
#include <cstring>

#include "common/check.h"

// Board values are 32-byte vectors; every function taking or returning one has internal
// linkage, so the ABI note GCC gives for them concerns nothing outside this file.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace rilo::env {
namespace {

// A whole board as one vector of kMaxSide 16-bit rows (GCC vector extension; two SSE
// registers on x86-64). A breadth-first layer is then a few dozen register instructions.
using Board = BitRow __attribute__((vector_size(kMaxSide * sizeof(BitRow))));
static_assert(sizeof(Board) == sizeof(Bitboard::rows));

Board Load(const Bitboard& b) {
  Board v;
  std::memcpy(&v, b.rows.data(), sizeof v);
  return v;
}

Bitboard Store(const Board& v) {
  Bitboard b;
  std::memcpy(b.rows.data(), &v, sizeof v);
  return b;
}

bool Any(const Board& v) {
  uint64_t parts[sizeof(Board) / sizeof(uint64_t)];
  std::memcpy(parts, &v, sizeof v);
  uint64_t any = 0;
  for (uint64_t p : parts) any |= p;
  return any != 0;
}

// result[r] = v[r - DR]: every row moved DR rows down, zeros shifted in.
template <int DR>
inline Board ShiftRows(const Board& v) {
  static_assert(kMaxSide == 16, "the shuffles below spell out 16 rows");
  constexpr Board z{};
  if constexpr (DR == 0) {
    return v;
  } else if constexpr (DR == 1) {
    return __builtin_shufflevector(v, z, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14);
  } else if constexpr (DR == 2) {
    return __builtin_shufflevector(v, z, 16, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13);
  } else if constexpr (DR == -1) {
    return __builtin_shufflevector(v, z, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
  } else {
    static_assert(DR == -2);
    return __builtin_shufflevector(v, z, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 16);
  }
}

// Which column offsets (bit dcol + 2) the moves of each row offset (index drow + 2) use.
template <const auto& kMoves>
constexpr std::array<unsigned, 5> ColumnOffsetsByRow() {
  std::array<unsigned, 5> masks{};
  for (const Move& m : kMoves) masks[m.drow + 2] |= 1u << (m.dcol + 2);
  return masks;
}

// Every row shifted by each column offset in kOffsets, united; bits past column 15 drop out.
template <unsigned kOffsets>
inline Board ShiftColumns(const Board& v) {
  Board out{};
  if constexpr ((kOffsets & 1u) != 0) out |= v >> 2;
  if constexpr ((kOffsets & 2u) != 0) out |= v >> 1;
  if constexpr ((kOffsets & 4u) != 0) out |= v;
  if constexpr ((kOffsets & 8u) != 0) out |= v << 1;
  if constexpr ((kOffsets & 16u) != 0) out |= v << 2;
  return out;
}

template <int DR, unsigned kOffsets>
inline Board MovesWithRowOffset(const Board& from) {
  if constexpr (kOffsets == 0) {
    return Board{};
  } else {
    return ShiftRows<DR>(ShiftColumns<kOffsets>(from));
  }
}

// Every cell one move from `from`; bits may land past the width, where masks clear them.
template <const auto& kMoves>
inline Board ExpandBoard(const Board& from) {
  constexpr std::array<unsigned, 5> kOffsets = ColumnOffsetsByRow<kMoves>();
  return MovesWithRowOffset<-2, kOffsets[0]>(from) | MovesWithRowOffset<-1, kOffsets[1]>(from) |
         MovesWithRowOffset<0, kOffsets[2]>(from) | MovesWithRowOffset<1, kOffsets[3]>(from) |
         MovesWithRowOffset<2, kOffsets[4]>(from);
}

template <const auto& kMoves>
void DistancesFromGoal(const GridMap& map, DistanceField* out) {
  const Board free = Load(map.FreeCells());
  Bitboard start;
  start.Set(map.Row(map.goal), map.Col(map.goal));
  Board visited = Load(start);
  Board frontier = visited;
  out->steps[map.goal] = 0;
  // Every move set is closed under negation, so searching outward from the goal gives each
  // cell's distance to it.
  for (uint16_t d = 1;; ++d) {
    const Board next = ExpandBoard<kMoves>(frontier) & free & ~visited;
    if (!Any(next)) return;
    visited |= next;
    const Bitboard layer = Store(next);
    for (int r = 0; r < map.height; ++r) {
      for (unsigned bits = layer.rows[r]; bits != 0; bits &= bits - 1) {
        out->steps[r * map.width + std::countr_zero(bits)] = d;
      }
    }
    frontier = next;
  }
}

template <const auto& kMoves>
bool ReachesGoal(const GridMap& map, int from_cell, int max_actions) {
  const Board free = Load(map.FreeCells());
  Bitboard goal_board;
  goal_board.Set(map.Row(map.goal), map.Col(map.goal));
  const Board goal = Load(goal_board);
  Bitboard start;
  start.Set(map.Row(from_cell), map.Col(from_cell));
  Board visited = Load(start);
  Board frontier = visited;
  for (int actions = 1; actions <= max_actions; ++actions) {
    const Board next = ExpandBoard<kMoves>(frontier) & free & ~visited;
    if (Any(next & goal)) return true;
    if (!Any(next)) return false;
    visited |= next;
    frontier = next;
  }
  return false;
}

}  // namespace

Bitboard Expand(const Bitboard& from, MoveStyle style, int width, int height) {
  const Board in = Load(from);
  Board out{};
  switch (style) {
    case MoveStyle::kFourWay:
      out = ExpandBoard<internal::kFourWayMoves>(in);
      break;
    case MoveStyle::kKing:
      out = ExpandBoard<internal::kKingMoves>(in);
      break;
    case MoveStyle::kKnight:
      out = ExpandBoard<internal::kKnightMoves>(in);
      break;
    case MoveStyle::kSixteenWay:
      out = ExpandBoard<internal::kSixteenWayMoves>(in);
      break;
  }
  Bitboard result = Store(out);
  const BitRow mask = RowMask(width);
  for (int r = 0; r < kMaxSide; ++r) {
    result.rows[r] = r < height ? static_cast<BitRow>(result.rows[r] & mask) : BitRow{0};
  }
  return result;
}

void ComputeDistances(const GridMap& map, MoveStyle style, DistanceField* out) {
  RILO_CHECK_GE(map.goal, 0);
  out->width = map.width;
  out->height = map.height;
  std::fill_n(out->steps.begin(), map.width * map.height, DistanceField::kUnreachable);
  switch (style) {
    case MoveStyle::kFourWay:
      return DistancesFromGoal<internal::kFourWayMoves>(map, out);
    case MoveStyle::kKing:
      return DistancesFromGoal<internal::kKingMoves>(map, out);
    case MoveStyle::kKnight:
      return DistancesFromGoal<internal::kKnightMoves>(map, out);
    case MoveStyle::kSixteenWay:
      return DistancesFromGoal<internal::kSixteenWayMoves>(map, out);
  }
}

bool CanReachGoal(const GridMap& map, MoveStyle style, int from_cell, int max_actions) {
  if (from_cell == map.goal) return true;
  if (map.IsTrap(from_cell)) return false;
  switch (style) {
    case MoveStyle::kFourWay:
      return ReachesGoal<internal::kFourWayMoves>(map, from_cell, max_actions);
    case MoveStyle::kKing:
      return ReachesGoal<internal::kKingMoves>(map, from_cell, max_actions);
    case MoveStyle::kKnight:
      return ReachesGoal<internal::kKnightMoves>(map, from_cell, max_actions);
    case MoveStyle::kSixteenWay:
      return ReachesGoal<internal::kSixteenWayMoves>(map, from_cell, max_actions);
  }
  return false;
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
