// A set of grid cells as one 32-bit mask per row (bit c = column c): the representation that
// makes map generation and breadth-first search cost a few hundred nanoseconds.
// Thread safety: a value type.
#ifndef RILO_ENV_BITBOARD_H_
#define RILO_ENV_BITBOARD_H_

#include <array>
#include <bit>
#include <cstdint>

namespace rilo::env {

inline constexpr int kMaxSide = 32;
inline constexpr int kMaxCells = kMaxSide * kMaxSide;

struct Bitboard {
  std::array<uint32_t, kMaxSide> rows{};

  bool Test(int row, int col) const { return ((rows[row] >> col) & 1u) != 0; }
  void Set(int row, int col) { rows[row] |= uint32_t{1} << col; }
  void Clear(int row, int col) { rows[row] &= ~(uint32_t{1} << col); }

  bool Any(int height) const {
    uint32_t any = 0;
    for (int r = 0; r < height; ++r) any |= rows[r];
    return any != 0;
  }
  int Count(int height) const {
    int n = 0;
    for (int r = 0; r < height; ++r) n += std::popcount(rows[r]);
    return n;
  }
  friend bool operator==(const Bitboard&, const Bitboard&) = default;
};

// Mask of the low `width` bits: the columns of a row.
constexpr uint32_t RowMask(int width) {
  return width >= 32 ? ~uint32_t{0} : (uint32_t{1} << width) - 1u;
}

}  // namespace rilo::env

#endif  // RILO_ENV_BITBOARD_H_
