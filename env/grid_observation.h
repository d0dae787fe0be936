// The paper's observation of a grid world state: grid-f sees the whole map as one plane,
// grid-p a view_size x view_size window centred on the agent (cells beyond the grid read as
// walls); both add the agent's (x, y) = ((col + 0.5) / width, (row + 0.5) / height). One
// encoder serves GridWorld (every step) and whoever rebuilds observations from a logged
// layout and positions (the learner), so both see the same bytes.
// Thread safety: one encoder per thread.
#ifndef RILO_ENV_GRID_OBSERVATION_H_
#define RILO_ENV_GRID_OBSERVATION_H_

#include <array>

#include "env/environment.h"
#include "env/grid_config.h"
#include "env/grid_map.h"

namespace rilo::env {

// The observation spec of a config.
ObservationSpec GridObservationSpec(const GridConfig& config);

class GridObservationEncoder {
 public:
  // `config` must have passed ValidateGridConfig.
  explicit GridObservationEncoder(const GridConfig& config);

  // Encodes the static part of a map (traps, walls, goal); call once per episode.
  void SetMap(const GridMap& map);
  // Writes the observation with the agent on (row, col) of the current map: spec.map_floats()
  // floats to `map`, 2 to `features`.
  void Write(int row, int col, float* map, float* features) const;

  const ObservationSpec& spec() const { return spec_; }

 private:
  GridKind kind_;
  int view_;
  ObservationSpec spec_;
  int width_ = 0;
  int height_ = 0;
  // The map in the paper's encoding, without the agent; 16 floats of slack for SetMap.
  std::array<float, kMaxCells + 16> plane_{};
};

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_OBSERVATION_H_
