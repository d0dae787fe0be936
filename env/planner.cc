#include "env/planner.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <span>
#include <utility>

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
  static_assert(kMaxSide == 16, "a board is two 16-byte halves of 8 rows each");
  static_assert(DR >= -2 && DR <= 2);
  if constexpr (DR == 0) {
    return v;
  } else {
#if defined(__SSE2__)
    // As byte shifts of the two halves (rows 0-7 and 8-15), with the rows that cross from one
    // half to the other carried over: four SSE2 instructions. GCC lowers the same move written
    // as a lane shuffle to one lane insert per row without SSSE3, which the x86-64 baseline
    // lacks.
    struct Halves {
      __m128i low;
      __m128i high;
    };
    const Halves in = std::bit_cast<Halves>(v);
    Halves out;
    if constexpr (DR > 0) {
      out.low = _mm_slli_si128(in.low, 2 * DR);
      out.high = _mm_or_si128(_mm_slli_si128(in.high, 2 * DR), _mm_srli_si128(in.low, 16 - 2 * DR));
    } else {
      out.high = _mm_srli_si128(in.high, -2 * DR);
      out.low = _mm_or_si128(_mm_srli_si128(in.low, -2 * DR), _mm_slli_si128(in.high, 16 + 2 * DR));
    }
    return std::bit_cast<Board>(out);
#else
    constexpr Board z{};
    if constexpr (DR == 1) {
      return __builtin_shufflevector(v, z, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14);
    } else if constexpr (DR == 2) {
      return __builtin_shufflevector(v, z, 16, 16, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13);
    } else if constexpr (DR == -1) {
      return __builtin_shufflevector(v, z, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
    } else {
      return __builtin_shufflevector(v, z, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 16);
    }
#endif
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

inline Board AllCells() {
  Board all;
  for (int r = 0; r < kMaxSide; ++r) all[r] = 0xffff;
  return all;
}

// near[(dr + 2) * 5 + dc + 2][x] = free[x + (dr, dc)]: the free cells seen from every offset a
// path's cell can have, shifted once per map rather than once per path.
using Near = std::array<Board, 25>;

template <int DC>
inline Board ShiftColumnsBy(const Board& v) {
  if constexpr (DC >= 0) {
    return v << DC;
  } else {
    return v >> -DC;
  }
}

// Row shifts cost the most (lanes moved across registers), so each is done once and the
// column shifts, which commute with them, are applied to its result.
template <size_t... K>
Near NearOf(const Board& free, std::index_sequence<K...>) {
  const std::array<Board, 5> rows{ShiftRows<2>(free), ShiftRows<1>(free), free, ShiftRows<-1>(free),
                                  ShiftRows<-2>(free)};
  return Near{ShiftColumnsBy<2 - static_cast<int>(K) % 5>(rows[K / 5])...};
}

inline const Board& NearAt(const Near& near, Move offset) {
  return near[static_cast<size_t>((offset.drow + 2) * 5 + offset.dcol + 2)];
}

// The cells from which move I of kMoves has a way through free cells (WayThrough).
template <const auto& kMoves, size_t I>
inline Board WayOf(const Near& near) {
  constexpr Move m = kMoves[I];
  if constexpr (!IsJump(m)) {
    return AllCells();
  } else {
    constexpr JumpPaths paths = PathsOf(m);
    Board ways{};
    for (int p = 0; p < paths.count; ++p) {
      Board way = NearAt(near, paths.cells[p][0]);
      for (int i = 1; i < paths.between; ++i) way &= NearAt(near, paths.cells[p][i]);
      ways |= way;
    }
    return ways;
  }
}

// Each move of kMoves with the cells it may be made from.
template <const auto& kMoves>
struct MovesThrough {
  std::array<Board, kMoves.size()> from;
};

template <const auto& kMoves, size_t... I>
MovesThrough<kMoves> MovesThroughOf(const Board& free, std::index_sequence<I...>) {
  const Near near = NearOf(free, std::make_index_sequence<25>());
  return MovesThrough<kMoves>{{WayOf<kMoves, I>(near)...}};
}

template <const auto& kMoves>
MovesThrough<kMoves> MovesThroughOf(const GridMap& map) {
  return MovesThroughOf<kMoves>(Load(map.FreeCells()), std::make_index_sequence<kMoves.size()>());
}

// The moves of kMoves with row offset DR, each from its cells, shifted along the row.
template <const auto& kMoves, int DR, size_t I>
inline void AddRowMove(const Board& from, const MovesThrough<kMoves>& m, Board* cols) {
  if constexpr (kMoves[I].drow == DR) *cols |= ShiftColumnsBy<kMoves[I].dcol>(from & m.from[I]);
}

template <const auto& kMoves, int DR, size_t... I>
inline Board RowMoves(const Board& from, const MovesThrough<kMoves>& m, std::index_sequence<I...>) {
  Board cols{};
  (AddRowMove<kMoves, DR, I>(from, m, &cols), ...);
  return ShiftRows<DR>(cols);
}

// Every cell one move from `from` that the move may be made from, one row shift per row
// offset. The ways of a move and of its negation are the same paths walked back, so this also
// gives the cells from which one move reaches `from`: the search outward from the goal below
// stays right.
template <const auto& kMoves>
inline Board ExpandThrough(const Board& from, const MovesThrough<kMoves>& m) {
  constexpr auto kAll = std::make_index_sequence<kMoves.size()>();
  return RowMoves<kMoves, -2>(from, m, kAll) | RowMoves<kMoves, -1>(from, m, kAll) |
         RowMoves<kMoves, 0>(from, m, kAll) | RowMoves<kMoves, 1>(from, m, kAll) |
         RowMoves<kMoves, 2>(from, m, kAll);
}

// Breadth-first search outward from the goal; `expand` gives the cells one move from a set.
template <typename Expand>
void DistancesFromGoal(const GridMap& map, DistanceField* out, const Expand& expand) {
  const Board free = Load(map.FreeCells());
  Bitboard start;
  start.Set(map.Row(map.goal), map.Col(map.goal));
  Board visited = Load(start);
  Board frontier = visited;
  out->steps[map.goal] = 0;
  // Every move set is closed under negation, so searching outward from the goal gives each
  // cell's distance to it.
  for (uint16_t d = 1;; ++d) {
    const Board next = expand(frontier) & free & ~visited;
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

template <typename Expand>
bool ReachesGoal(const GridMap& map, int from_cell, int max_actions, const Expand& expand) {
  const Board free = Load(map.FreeCells());
  Bitboard goal_board;
  goal_board.Set(map.Row(map.goal), map.Col(map.goal));
  const Board goal = Load(goal_board);
  Bitboard start;
  start.Set(map.Row(from_cell), map.Col(from_cell));
  Board visited = Load(start);
  Board frontier = visited;
  for (int actions = 1; actions <= max_actions; ++actions) {
    const Board next = expand(frontier) & free & ~visited;
    if (Any(next & goal)) return true;
    if (!Any(next)) return false;
    visited |= next;
    frontier = next;
  }
  return false;
}

template <const auto& kMoves, typename F>
auto WithWaysThrough(const GridMap& map, const F& f) {
  const MovesThrough<kMoves> through = MovesThroughOf<kMoves>(map);
  return f([&through](const Board& b) { return ExpandThrough<kMoves>(b, through); });
}

// Calls f with the search's expansion for `rules` on `map`: the compile-time move tables
// where only the landing cell counts, the ways through where walls stop jumps.
template <typename F>
auto WithExpansion(const GridMap& map, const MoveRules& rules, const F& f) {
  if (rules.walls_stop_jumps && rules.style == MoveStyle::kKnight) {
    return WithWaysThrough<internal::kKnightMoves>(map, f);
  }
  if (rules.walls_stop_jumps && rules.style == MoveStyle::kSixteenWay) {
    return WithWaysThrough<internal::kSixteenWayMoves>(map, f);
  }
  switch (rules.style) {
    case MoveStyle::kFourWay:
      return f([](const Board& b) { return ExpandBoard<internal::kFourWayMoves>(b); });
    case MoveStyle::kKing:
      return f([](const Board& b) { return ExpandBoard<internal::kKingMoves>(b); });
    case MoveStyle::kKnight:
      return f([](const Board& b) { return ExpandBoard<internal::kKnightMoves>(b); });
    case MoveStyle::kSixteenWay:
      break;
  }
  return f([](const Board& b) { return ExpandBoard<internal::kSixteenWayMoves>(b); });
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

MoveRules MoveRulesOf(const GridConfig& config) {
  return MoveRules{config.moves,
                   config.kind == GridKind::kPartial && config.wall_rule == WallRule::kPaper};
}

// The ways of every move of kMoves, as bitboards.
template <const auto& kMoves>
Ways WaysOf(const GridMap& map) {
  const MovesThrough<kMoves> through = MovesThroughOf<kMoves>(map);
  Ways ways{};
  for (size_t a = 0; a < kMoves.size(); ++a) ways[a] = Store(through.from[a]);
  return ways;
}

Bitboard WayThrough(const GridMap& map, Move m) {
  // Every jump is one of 16-way's moves (the knight's among them).
  const auto& jumps = internal::kSixteenWayMoves;
  const auto at = std::find(jumps.begin(), jumps.end(), m);
  if (at == jumps.end()) return Store(AllCells());
  return WaysOf<internal::kSixteenWayMoves>(map)[static_cast<size_t>(at - jumps.begin())];
}

void ComputeDistances(const GridMap& map, const MoveRules& rules, DistanceField* out) {
  RILO_CHECK_GE(map.goal, 0);
  out->width = map.width;
  out->height = map.height;
  std::fill_n(out->steps.begin(), map.width * map.height, DistanceField::kUnreachable);
  WithExpansion(map, rules, [&](const auto& expand) { DistancesFromGoal(map, out, expand); });
}

bool CanReachGoal(const GridMap& map, const MoveRules& rules, int from_cell, int max_actions) {
  if (from_cell == map.goal) return true;
  if (map.IsTrap(from_cell)) return false;
  return WithExpansion(map, rules, [&](const auto& expand) {
    return ReachesGoal(map, from_cell, max_actions, expand);
  });
}

int LandingCell(const GridMap& map, MoveStyle style, int cell, int action) {
  const Move m = Moves(style)[action];
  const int row = map.Row(cell) + m.drow;
  const int col = map.Col(cell) + m.dcol;
  return map.InGrid(row, col) ? map.Cell(row, col) : -1;
}

Ways WaysOf(const GridMap& map, const MoveRules& rules) {
  if (rules.walls_stop_jumps && rules.style == MoveStyle::kKnight) {
    return WaysOf<internal::kKnightMoves>(map);
  }
  if (rules.walls_stop_jumps && rules.style == MoveStyle::kSixteenWay) {
    return WaysOf<internal::kSixteenWayMoves>(map);
  }
  Ways ways{};
  for (int a = 0; a < NumActions(rules.style); ++a)
    ways[static_cast<size_t>(a)] = Store(AllCells());
  return ways;
}

bool HasFreeWalk(const GridMap& map, int row, int col, const JumpPaths& paths) {
  for (int p = 0; p < paths.count; ++p) {
    bool free = true;
    for (int i = 0; i < paths.between && free; ++i) {
      const int r = row + paths.cells[p][i].drow;
      const int c = col + paths.cells[p][i].dcol;
      free = map.InGrid(r, c) && !map.traps.Test(r, c);
    }
    if (free) return true;
  }
  return paths.count == 0;
}

bool MoveSafe(const GridMap& map, MoveStyle style, const Ways& ways, int cell, int action) {
  const int to = LandingCell(map, style, cell, action);
  if (to < 0 || map.IsTrap(to)) return false;
  return ways[action].Test(map.Row(cell), map.Col(cell));
}

void PlannerExpert::Plan(const GridMap& map) {
  map_ = map;
  ComputeDistances(map_, rules_, &distances_);
  ways_ = WaysOf(map_, rules_);
}

int PlannerExpert::Act(int cell) {
  RILO_CHECK_GT(map_.width, 0) << "PlannerExpert::Act before Plan";
  const int n = NumActions(rules_.style);
  const uint16_t here = distances_.At(cell);
  int best[16];
  int num_best = 0;
  int safe[16];
  int num_safe = 0;
  for (int a = 0; a < n; ++a) {
    if (!MoveSafe(map_, rules_.style, ways_, cell, a)) continue;
    const int to = LandingCell(map_, rules_.style, cell, a);
    safe[num_safe++] = a;
    if (here != DistanceField::kUnreachable && distances_.At(to) + 1 == here) best[num_best++] = a;
  }
  if (num_best > 0) return best[rng_.Uniform(static_cast<uint32_t>(num_best))];
  if (num_safe > 0) return safe[rng_.Uniform(static_cast<uint32_t>(num_safe))];
  return 0;
}

}  // namespace rilo::env
