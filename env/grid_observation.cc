#include "env/grid_observation.h"

#include <cstring>

namespace rilo::env {
namespace {

// kTrapsOfByte[b][i]: the encoding of a cell whose trap bit is bit i of b.
constexpr std::array<std::array<float, 8>, 256> MakeTrapTable() {
  std::array<std::array<float, 8>, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    for (unsigned i = 0; i < 8; ++i) table[b][i] = ((b >> i) & 1u) ? kTrapValue : kEmptyValue;
  }
  return table;
}
constexpr auto kTrapsOfByte = MakeTrapTable();

}  // namespace

ObservationSpec GridObservationSpec(const GridConfig& config) {
  const int side = config.kind == GridKind::kFull ? config.size : config.view_size;
  return ObservationSpec{1, side, side, 2};
}

GridObservationEncoder::GridObservationEncoder(const GridConfig& config)
    : kind_(config.kind), view_(config.view_size), spec_(GridObservationSpec(config)) {}

void GridObservationEncoder::SetMap(const GridMap& map) {
  width_ = map.width;
  height_ = map.height;
  // Eight cells per table lookup, branch-free (a random trap layout mispredicts a branch every
  // few cells); each row writes all 16 columns and the next row overwrites what spilled past
  // the width (plane_ has room for the last row's spill).
  float* cell = plane_.data();
  for (int r = 0; r < map.height; ++r) {
    const unsigned traps = map.traps.rows[r];
    std::memcpy(cell, kTrapsOfByte[traps & 0xffu].data(), 8 * sizeof(float));
    std::memcpy(cell + 8, kTrapsOfByte[traps >> 8].data(), 8 * sizeof(float));
    cell += map.width;
  }
  plane_[map.goal] = kGoalValue;
}

void GridObservationEncoder::Write(int row, int col, float* map, float* features) const {
  if (kind_ == GridKind::kFull) {
    std::memcpy(map, plane_.data(), sizeof(float) * static_cast<size_t>(width_ * height_));
    map[row * width_ + col] = kAgentValue;
  } else {
    const int half = view_ / 2;
    for (int i = 0; i < view_; ++i) {
      const int r = row - half + i;
      for (int j = 0; j < view_; ++j) {
        const int c = col - half + j;
        const bool inside = r >= 0 && r < height_ && c >= 0 && c < width_;
        map[i * view_ + j] = inside ? plane_[r * width_ + c] : kTrapValue;
      }
    }
    map[half * view_ + half] = kAgentValue;
  }
  features[0] = (static_cast<float>(col) + 0.5f) / static_cast<float>(width_);
  features[1] = (static_cast<float>(row) + 0.5f) / static_cast<float>(height_);
}

}  // namespace rilo::env
