// grid-f and grid-p (paper appendix A) behind the Environment interface. Every Reset draws a
// new solvable map (map_generator.h); Step moves the agent by one move of its style, landing
// only counting (knight and 16-way jump) except where grid-p's walls stop jumps (WallRule); a
// trap, a wall or leaving the grid ends the episode with -1, the goal with +1. Observations:
// grid_observation.h.
// Thread safety: one GridWorld per thread.
#ifndef RILO_ENV_GRID_WORLD_H_
#define RILO_ENV_GRID_WORLD_H_

#include <array>
#include <span>

#include "env/environment.h"
#include "env/grid_config.h"
#include "env/grid_map.h"
#include "env/grid_observation.h"
#include "env/map_generator.h"
#include "env/planner.h"

namespace rilo::env {

class GridWorld final : public Environment {
 public:
  // Validates `config` (throws InputError) and seeds the random stream with `seed`.
  explicit GridWorld(const GridConfig& config, uint64_t seed = 0);

  // Puts `map` into play with the agent on map.start: for tests and for replaying logs.
  // Throws InputError when the map does not fit this world's size or the start is not free.
  void ResetTo(const GridMap& map);

  void WriteObservation(float* map, float* features) const override;
  void RecordEpisode(StateRecorder& out) const override;  // the layout (map at reset)
  void RecordState(StateRecorder& out) const override;    // the agent's cell

  const GridConfig& config() const { return config_; }
  const GridMap& map() const { return map_; }
  // The agent's cell (row * width + col).
  int agent() const { return agent_; }
  const MapGenerator& generator() const { return generator_; }
  // Planner distances of the current map; kept up to date only with the dense reward.
  const DistanceField& distances() const { return distances_; }

 private:
  struct Validated {};
  GridWorld(const GridConfig& validated, uint64_t seed, Validated);
  void DoReset(Rng& rng) override;
  StepResult DoStep(int action) override;
  // Derives the per-episode state (the encoded plane, distances) from map_.
  void PrepareEpisode();
  float ShapedDistance(int cell) const;

  GridConfig config_;
  MapGenerator generator_;
  GridObservationEncoder encoder_;
  std::span<const Move> moves_;
  MoveRules rules_;
  std::array<JumpPaths, 16> paths_{};  // by action, where walls stop jumps
  GridMap map_;
  int agent_ = -1;
  int agent_row_ = -1;  // kept beside agent_ so steps need no division
  int agent_col_ = -1;
  DistanceField distances_{};
};

}  // namespace rilo::env

#endif  // RILO_ENV_GRID_WORLD_H_
