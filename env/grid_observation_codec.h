// The grids' observation codec (env/observation_codec.h): a logged trajectory's layout and
// agent cells, through the same GridObservationEncoder GridWorld uses, so that the observation
// a role rebuilds equals the world's byte for byte.
// Thread safety: one codec per thread.
#ifndef RILO_ENV_GRID_OBSERVATION_CODEC_H_
#define RILO_ENV_GRID_OBSERVATION_CODEC_H_

#include <cstdint>
#include <span>

#include "env/grid_config.h"
#include "env/grid_observation.h"
#include "env/observation_codec.h"

namespace rilo::env {

// A StateRecord's layout and positions, through the encoder.
class GridObservationCodec final : public ObservationCodec {
 public:
  // `config` must have passed ValidateGridConfig.
  explicit GridObservationCodec(const GridConfig& config);

  // Throws InputError for a layout of another size than the config's, a damaged layout
  // (DecodeCells), no states, a position outside the grid, or poses.
  int Check(const StateRecord& states) const override;
  int Begin(const StateRecord& states) override;
  void Write(int s, float* map, float* features) override;

 private:
  // Check's tests but the decoding of the layout's cells.
  void CheckAllButCells(const StateRecord& states) const;

  GridObservationEncoder encoder_;
  int size_;
  int width_ = 0;
  std::span<const int32_t> positions_;
};

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_OBSERVATION_CODEC_H_
