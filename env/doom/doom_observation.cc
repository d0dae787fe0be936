#include "env/doom/doom_observation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rilo::env::doom {

ObservationSpec DoomObservationSpec(const DoomConfig& config) {
  return {(config.grey ? 1 : 3) * config.frame_stack, config.frame_height, config.frame_width, 0};
}

Pose RecordedPose(const Pose& pose) {
  return {pose.position.cast<float>().cast<double>(),
          static_cast<double>(static_cast<float>(pose.angle))};
}

void WriteFramePlanes(const uint8_t* frame, size_t pixels, bool grey, float* planes) {
  constexpr float kScale = 1.0f / 255.0f;
  if (grey) {
    for (size_t p = 0; p < pixels; ++p) {
      const uint8_t* px = frame + p * 3;
      planes[p] = (0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2]) * kScale;
    }
    return;
  }
  for (size_t p = 0; p < pixels; ++p) {
    for (size_t c = 0; c < 3; ++c) planes[c * pixels + p] = frame[p * 3 + c] * kScale;
  }
}

DoomObservationCodec::DoomObservationCodec(const DoomConfig& config)
    : ObservationCodec(DoomObservationSpec(config)),
      config_(config),
      level_(MyWayHome()),
      renderer_(level_, config.frame_width, config.frame_height),
      frame_bytes_(static_cast<size_t>(config.frame_width) * config.frame_height * 3),
      frames_(frame_bytes_ * static_cast<size_t>(config.frame_stack)),
      slot_state_(static_cast<size_t>(config.frame_stack), -1) {}

int DoomObservationCodec::Check(const StateRecord& states) const {
  if (!states.positions.empty() || !states.layout_cells.empty()) {
    throw InputError("a doom-myway trajectory carries a grid layout or cells");
  }
  if (states.poses.empty() || states.poses.size() % 3 != 0) {
    throw InputError("doom-myway poses: " + std::to_string(states.poses.size()) +
                     " values; expected 3 (x, y, angle) per state, at least one state");
  }
  for (size_t i = 0; i < states.poses.size(); i += 3) {
    const float x = states.poses[i];
    const float y = states.poses[i + 1];
    const float angle = states.poses[i + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(angle) ||
        level_.BoxHitsWall({x, y}) || x < level_.min.x() || x > level_.max.x() ||
        y < level_.min.y() || y > level_.max.y()) {
      throw InputError("doom-myway pose " + std::to_string(i / 3) + " (" + std::to_string(x) +
                       ", " + std::to_string(y) + ", " + std::to_string(angle) +
                       ") is not a place the player fits");
    }
  }
  return static_cast<int>(states.poses.size() / 3);
}

int DoomObservationCodec::Begin(const StateRecord& states) {
  const int count = Check(states);
  poses_ = states.poses;
  std::fill(slot_state_.begin(), slot_state_.end(), -1);
  return count;
}

const uint8_t* DoomObservationCodec::FrameOf(int s) {
  const auto slot = static_cast<size_t>(s % config_.frame_stack);
  uint8_t* frame = &frames_[slot * frame_bytes_];
  if (slot_state_[slot] != s) {
    const auto i = static_cast<size_t>(s) * 3;
    renderer_.Render({{poses_[i], poses_[i + 1]}, poses_[i + 2]}, frame);
    slot_state_[slot] = s;
  }
  return frame;
}

void DoomObservationCodec::Write(int s, float* map, float* /*features*/) {
  const size_t pixels = static_cast<size_t>(config_.frame_width) * config_.frame_height;
  const size_t planes = config_.grey ? 1 : 3;
  for (int k = 0; k < config_.frame_stack; ++k) {
    const int state = std::max(0, s - config_.frame_stack + 1 + k);
    WriteFramePlanes(FrameOf(state), pixels, config_.grey,
                     map + static_cast<size_t>(k) * planes * pixels);
  }
}

}  // namespace rilo::env::doom
