// doom-myway: the "my way home" navigation task behind the Environment interface. Each action
// holds its buttons for action_repeat engine tics (player.h); touching the vest ends the
// episode with +1, and the episode times out at timeout_tics. The observation is the last
// frame_stack first-person frames (renderer.h) at frame_width x frame_height, oldest first,
// as channel planes of floats in [0, 1]: 3 (RGB) or 1 (grey) per frame; no extra features.
// Thread safety: one DoomWorld per thread.
#ifndef RILO_ENV_DOOM_DOOM_WORLD_H_
#define RILO_ENV_DOOM_DOOM_WORLD_H_

#include <cstdint>
#include <vector>

#include "env/doom/distance_field.h"
#include "env/doom/doom_config.h"
#include "env/doom/doom_observation.h"
#include "env/doom/level.h"
#include "env/doom/player.h"
#include "env/doom/renderer.h"
#include "env/environment.h"

namespace rilo::env::doom {

class DoomWorld final : public Environment {
 public:
  // Validates `config` (throws InputError) and seeds the random stream with `seed`.
  explicit DoomWorld(const DoomConfig& config, uint64_t seed = 0);

  // Starts an episode at `pose`, standing still: for tests and for replaying logs. Throws
  // InputError when the player does not fit there.
  void ResetTo(const Pose& pose);

  void WriteObservation(float* map, float* features) const override;
  void RecordEpisode(StateRecorder& out) const override;  // nothing: the level is fixed
  void RecordState(StateRecorder& out) const override;    // RecordedPose(pose())

  const DoomConfig& config() const { return config_; }
  const PlayerState& player() const { return player_; }
  Pose pose() const { return {player_.position, player_.angle}; }
  // Engine tics of the current episode.
  int tics() const { return tics_; }
  const Level& level() const { return level_; }
  const DistanceField& distances() const { return distances_; }

 private:
  struct Validated {};
  DoomWorld(const DoomConfig& validated, uint64_t seed, Validated);
  void DoReset(Rng& rng) override;
  StepResult DoStep(int action) override;
  void StartAt(const Pose& pose);
  // Renders the current view into the newest slot of the frame ring.
  void PushFrame();

  DoomConfig config_;
  const Level& level_;
  const DistanceField& distances_;
  std::span<const Buttons> actions_;
  Renderer renderer_;
  PlayerState player_;
  int tics_ = 0;
  size_t frame_bytes_;
  std::vector<uint8_t> frames_;  // frame_stack RGB frames, a ring
  int newest_ = 0;               // the ring slot of the newest frame
};

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_DOOM_WORLD_H_
