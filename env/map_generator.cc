#include "env/map_generator.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "env/planner.h"

namespace rilo::env {
namespace {

// No layout with the goal out of reach has ever needed more than a handful of redraws; a
// run of this many means a bug, not bad luck.
constexpr int kMaxRedraws = 100000;
// Trap layouts tried for one goal and start before those are drawn again.
constexpr int kTrapRedrawsPerPlacement = 1000;

void SetBorder(int size, GridMap* map) {
  const BitRow all = RowMask(size);
  const auto edges = static_cast<BitRow>(1u | (1u << (size - 1)));
  map->traps.rows[0] = all;
  map->traps.rows[size - 1] = all;
  for (int r = 1; r < size - 1; ++r) map->traps.rows[r] = edges;
}

}  // namespace

std::vector<int> GridFStartCells(int size, StartCells rule, int goal) {
  const int inner = size - 2;
  std::vector<int> cells;
  if (rule == StartCells::kLeftTriangle) {
    for (int i = 0; i < inner; ++i) {
      const int reach = std::min(i, inner - 1 - i);  // columns grow toward the middle row
      for (int j = 0; j <= reach; ++j) cells.push_back((i + 1) * size + (j + 1));
    }
    return cells;
  }
  // Inner coordinates: the goal's nearest corner is in its half along each axis (Euclidean
  // distance to a corner splits into a row and a column part), ties to the top and the left.
  const int gi = goal / size - 1;
  const int gj = goal % size - 1;
  const bool near_top = 2 * gi <= inner - 1;
  const bool near_left = 2 * gj <= inner - 1;
  // The triangle's right angle is at the corner opposite the nearest one; its hypotenuse is
  // the diagonal between the two corners beside the nearest one.
  const int row = near_top ? inner - 1 : 0;
  const int col = near_left ? inner - 1 : 0;
  const bool anti_diagonal = near_top == near_left;  // nearest top-left or bottom-right
  for (int i = 0; i < inner; ++i) {
    for (int j = 0; j < inner; ++j) {
      const bool on_diagonal = anti_diagonal ? i + j == inner - 1 : i == j;
      const int cell = (i + 1) * size + (j + 1);
      if ((i == row || j == col || on_diagonal) && cell != goal) cells.push_back(cell);
    }
  }
  return cells;
}

Room GridPRoom(int size, int room) {
  const int mid = size / 2;
  const int side = mid - 1;
  return Room{room < 2 ? 1 : mid + 1, room % 2 == 0 ? 1 : mid + 1, side};
}

int GridPRoomOf(int size, int row, int col) {
  const int mid = size / 2;
  if (row <= 0 || row >= size - 1 || col <= 0 || col >= size - 1) return -1;
  if (row == mid || col == mid) return -1;
  return (row > mid ? 2 : 0) + (col > mid ? 1 : 0);
}

MapGenerator::MapGenerator(const GridConfig& config)
    : config_(ValidateGridConfig(config)),
      trap_threshold_(static_cast<uint32_t>(std::lround(config.trap_probability * 65536.0))) {
  if (config_.kind == GridKind::kFull) {
    const int size = config_.size;
    start_cells_.resize(static_cast<size_t>(size) * size);
    for (int r = 1; r < size - 1; ++r) {
      for (int c = 1; c < size - 1; ++c) {
        start_cells_[r * size + c] = GridFStartCells(size, config_.start_cells, r * size + c);
      }
    }
  }
}

void MapGenerator::Generate(Rng& rng, GridMap* map) {
  ++maps_;
  if (config_.kind == GridKind::kFull) {
    GenerateFull(rng, map);
  } else {
    GeneratePartial(rng, map);
  }
}

void MapGenerator::DrawInnerTraps(Rng& rng, GridMap* map) const {
  // Bit-sliced Bernoulli draws: 64 cells at once from 16 random words. Reading the threshold
  // from its lowest set bit up, OR-ing in a random word for a 1 bit and AND-ing for a 0 bit
  // leaves each bit set with probability threshold / 2^16 exactly.
  const int size = config_.size;
  const int inner = size - 2;
  const int cells = inner * inner;
  uint64_t words[kMaxCells / 64 + 1];
  const int num_words = (cells + 63) / 64;
  const uint32_t t = trap_threshold_;
  for (int w = 0; w < num_words; ++w) {
    uint64_t bits = 0;
    if (t >= 65536) {
      bits = ~uint64_t{0};
    } else if (t > 0) {
      for (int b = std::countr_zero(t); b < 16; ++b) {
        bits = ((t >> b) & 1u) ? (bits | rng.Next()) : (bits & rng.Next());
      }
    }
    words[w] = bits;
  }
  const BitRow inner_mask = RowMask(inner);
  for (int i = 0; i < inner; ++i) {
    const int offset = i * inner;
    const int word = offset / 64;
    const int shift = offset % 64;
    uint64_t row = words[word] >> shift;
    if (shift + inner > 64) row |= words[word + 1] << (64 - shift);
    map->traps.rows[i + 1] = static_cast<BitRow>(map->traps.rows[i + 1] |
                                                 ((static_cast<unsigned>(row) & inner_mask) << 1));
  }
}

void MapGenerator::GenerateFull(Rng& rng, GridMap* map) {
  const int size = config_.size;
  const int inner = size - 2;
  map->width = size;
  map->height = size;
  for (int attempt = 0;; ++attempt) {
    RILO_CHECK_LT(attempt, kMaxRedraws) << "no solvable grid-f layout";
    // The goal and the start are drawn again only when many trap layouts failed them: some
    // pairs cannot be solved by a move style at all (a knight on the centre of a 5x5 map).
    if (attempt % kTrapRedrawsPerPlacement == 0) {
      const int goal_row = 1 + static_cast<int>(rng.Uniform(static_cast<uint32_t>(inner)));
      const int goal_col = 1 + static_cast<int>(rng.Uniform(static_cast<uint32_t>(inner)));
      map->goal = goal_row * size + goal_col;
      const std::vector<int>& starts = start_cells_[map->goal];
      do {
        map->start = starts[rng.Uniform(static_cast<uint32_t>(starts.size()))];
      } while (map->start == map->goal);
    }
    SetBorder(size, map);
    DrawInnerTraps(rng, map);
    map->traps.Clear(map->Row(map->goal), map->Col(map->goal));
    map->traps.Clear(map->Row(map->start), map->Col(map->start));
    if (CanReachGoal(*map, MoveRulesOf(config_), map->start, config_.max_actions)) return;
    ++redraws_;
  }
}

void MapGenerator::GeneratePartial(Rng& rng, GridMap* map) {
  const int size = config_.size;
  const int mid = size / 2;
  const int side = mid - 1;
  map->width = size;
  map->height = size;
  const int goal_room = static_cast<int>(rng.Uniform(4));
  const Room g = GridPRoom(size, goal_room);
  map->goal =
      (g.row + (goal_room < 2 ? 0 : side - 1)) * size + g.col + (goal_room % 2 == 0 ? 0 : side - 1);
  for (int attempt = 0;; ++attempt) {
    RILO_CHECK_LT(attempt, kMaxRedraws) << "no solvable grid-p layout";
    SetBorder(size, map);
    map->traps.rows[mid] = RowMask(size);
    for (int r = 1; r < size - 1; ++r) map->traps.Set(r, mid);
    // One passage in each of the four wall arms.
    const auto pick = [&] {
      return 1 + static_cast<int>(rng.Uniform(static_cast<uint32_t>(side)));
    };
    map->traps.Clear(pick(), mid);        // between the top rooms
    map->traps.Clear(mid + pick(), mid);  // between the bottom rooms
    map->traps.Clear(mid, pick());        // between the left rooms
    map->traps.Clear(mid, mid + pick());  // between the right rooms
    int start_room = static_cast<int>(rng.Uniform(3));
    if (start_room >= goal_room) ++start_room;
    const Room s = GridPRoom(size, start_room);
    map->start = (s.row + static_cast<int>(rng.Uniform(static_cast<uint32_t>(side)))) * size +
                 s.col + static_cast<int>(rng.Uniform(static_cast<uint32_t>(side)));
    if (CanReachGoal(*map, MoveRulesOf(config_), map->start, config_.max_actions)) return;
    ++redraws_;
  }
}

}  // namespace rilo::env
