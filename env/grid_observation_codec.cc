#include "env/grid_observation_codec.h"

#include <string>

#include "common/error.h"

namespace rilo::env {

GridObservationCodec::GridObservationCodec(const GridConfig& config)
    : ObservationCodec(GridObservationSpec(config)), encoder_(config), size_(config.size) {}

int GridObservationCodec::Check(const StateRecord& states) const {
  CheckAllButCells(states);
  DecodeCells(states.layout_width, states.layout_height, states.layout_cells);  // throws
  return static_cast<int>(states.positions.size());
}

void GridObservationCodec::CheckAllButCells(const StateRecord& states) const {
  if (states.layout_width != size_ || states.layout_height != size_) {
    throw InputError("trajectory layout " + std::to_string(states.layout_width) + "x" +
                     std::to_string(states.layout_height) + " does not fit the grid's " +
                     std::to_string(size_) + "x" + std::to_string(size_));
  }
  if (!states.poses.empty()) throw InputError("a grid trajectory carries doom-myway poses");
  if (states.positions.empty()) throw InputError("a grid trajectory without states");
  const int cells = size_ * size_;
  for (size_t i = 0; i < states.positions.size(); ++i) {
    const int32_t cell = states.positions[i];
    if (cell < 0 || cell >= cells) {
      throw InputError("trajectory state " + std::to_string(i) + " is at cell " +
                       std::to_string(cell) + ", outside the grid");
    }
  }
}

int GridObservationCodec::Begin(const StateRecord& states) {
  // The cells are decoded once, by the map that SetMap needs anyway (it throws as Check does).
  CheckAllButCells(states);
  encoder_.SetMap(DecodeCells(states.layout_width, states.layout_height, states.layout_cells));
  width_ = states.layout_width;
  positions_ = states.positions;
  return static_cast<int>(positions_.size());
}

void GridObservationCodec::Write(int s, float* map, float* features) {
  const int cell = positions_[static_cast<size_t>(s)];
  encoder_.Write(cell / width_, cell % width_, map, features);
}

}  // namespace rilo::env
