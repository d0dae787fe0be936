// A set of grid cells as one 16-bit mask per row (bit c = column c): the representation that
// makes map generation and breadth-first search cost a few hundred nanoseconds. Loops over
// all kMaxSide rows have a fixed trip count, so they compile to a few SIMD instructions.
// Thread safety: a value type.
#ifndef RILO_ENV_BITBOARD_H_
#define RILO_ENV_BITBOARD_H_

#include <array>
#include <bit>
#include <cstdint>

namespace rilo::env {

// Largest grid side. The paper's maps are 13x13; 16 keeps a whole map in 32 bytes.
inline constexpr int kMaxSide = 16;
inline constexpr int kMaxCells = kMaxSide * kMaxSide;

using BitRow = uint16_t;

// Mask of the low `width` bits: the columns of a row.
constexpr BitRow RowMask(int width) {
  return static_cast<BitRow>(width >= kMaxSide ? 0xffffu : (1u << width) - 1u);
}

struct Bitboard {
  std::array<BitRow, kMaxSide> rows{};

  bool Test(int row, int col) const { return ((rows[row] >> col) & 1u) != 0; }
  void Set(int row, int col) { rows[row] = static_cast<BitRow>(rows[row] | (1u << col)); }
  void Clear(int row, int col) { rows[row] = static_cast<BitRow>(rows[row] & ~(1u << col)); }

  bool Any() const {
    unsigned any = 0;
    for (BitRow r : rows) any |= r;
    return any != 0;
  }
  int Count() const {
    int n = 0;
    for (BitRow r : rows) n += std::popcount(r);
    return n;
  }
  friend bool operator==(const Bitboard&, const Bitboard&) = default;
};

}  // namespace rilo::env

#endif  // RILO_ENV_BITBOARD_H_
