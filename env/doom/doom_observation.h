// doom-myway's observation codec: rebuilds the observation of any state of a logged episode
// from the poses the log keeps, by drawing the frames again (drawing is cheaper than storing
// them: 2.9 us for a 42x42 frame, rilo_bench BM_DoomRender). DoomWorld draws its own frames
// from the same float-rounded poses, so a rebuilt observation equals the actor's byte for byte.
// Thread safety: one codec per thread.
#ifndef RILO_ENV_DOOM_DOOM_OBSERVATION_H_
#define RILO_ENV_DOOM_DOOM_OBSERVATION_H_

#include <cstdint>
#include <vector>

#include "env/doom/doom_config.h"
#include "env/doom/level.h"
#include "env/doom/renderer.h"
#include "env/observation_codec.h"

namespace rilo::env::doom {

ObservationSpec DoomObservationSpec(const DoomConfig& config);

// The pose as a log keeps it: each value rounded to float.
Pose RecordedPose(const Pose& pose);

// Writes one RGB frame (height x width x 3 bytes) as floats in [0, 1]: three planes, or one
// plane of luma (0.299 R + 0.587 G + 0.114 B) when `grey`.
void WriteFramePlanes(const uint8_t* frame, size_t pixels, bool grey, float* planes);

class DoomObservationCodec final : public ObservationCodec {
 public:
  // `config` must have passed ValidateDoomConfig.
  explicit DoomObservationCodec(const DoomConfig& config);

  // Throws InputError for no poses, a count that is not a multiple of 3, a value that is not
  // finite, a position where the player does not fit, or grid fields.
  int Check(const StateRecord& states) const override;
  int Begin(const StateRecord& states) override;
  // Frames of states s - frame_stack + 1 ... s, oldest first; before state 0, state 0's.
  void Write(int s, float* map, float* features) override;

 private:
  // The frame of state s, drawn once while it stays among the last frame_stack drawn.
  const uint8_t* FrameOf(int s);

  DoomConfig config_;
  const Level& level_;
  Renderer renderer_;
  size_t frame_bytes_;
  std::span<const float> poses_;
  std::vector<uint8_t> frames_;  // frame_stack slots
  std::vector<int> slot_state_;  // the state drawn in each slot, -1: none
};

}  // namespace rilo::env::doom

#endif  // RILO_ENV_DOOM_DOOM_OBSERVATION_H_
