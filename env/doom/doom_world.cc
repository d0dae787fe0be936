#include "env/doom/doom_world.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace rilo::env::doom {
namespace {

// Facing ranges of the fixed spawns (degrees), from the scenario's spawn spots.
constexpr double kSparseFacing = 0.0;
constexpr double kVerySparseFacing = 176.4;
constexpr double kFacingSpread = 3.6;
constexpr int kSparseTid = 10;
constexpr int kVerySparseTid = 15;

const DoomConfig& Checked(const DoomConfig& config) {
  ValidateDoomConfig(config);
  return config;
}

}  // namespace

DoomWorld::DoomWorld(const DoomConfig& config, uint64_t seed)
    : DoomWorld(Checked(config), seed, Validated{}) {}

DoomWorld::DoomWorld(const DoomConfig& validated, uint64_t seed, Validated)
    : Environment(DoomObservationSpec(validated),
                  static_cast<int>(ActionButtons(validated.actions).size()), MaxActions(validated),
                  /*timeout_reward=*/0.0f),
      config_(validated),
      level_(MyWayHome()),
      distances_(MyWayHomeDistances()),
      actions_(ActionButtons(validated.actions)),
      renderer_(level_, validated.frame_width, validated.frame_height),
      frame_bytes_(static_cast<size_t>(validated.frame_width) * validated.frame_height * 3),
      frames_(frame_bytes_ * static_cast<size_t>(validated.frame_stack)) {
  Seed(seed);
}

void DoomWorld::DoReset(Rng& rng) {
  Pose pose;
  double facing = 0.0;
  double spread = 360.0;
  int tid = 0;
  switch (config_.spawn) {
    case SpawnRule::kDense:
      tid = level_.spawns[rng.Uniform(static_cast<uint32_t>(level_.spawns.size()))].tid;
      break;
    case SpawnRule::kSparse:
      tid = kSparseTid;
      facing = kSparseFacing;
      spread = kFacingSpread;
      break;
    case SpawnRule::kVerySparse:
      tid = kVerySparseTid;
      facing = kVerySparseFacing;
      spread = kFacingSpread;
      break;
  }
  pose.position = level_.SpawnOf(tid).position;
  pose.angle = std::fmod(facing + spread * rng.UniformDouble(), 360.0);
  StartAt(pose);
}

void DoomWorld::ResetTo(const Pose& pose) {
  if (!std::isfinite(pose.position.x()) || !std::isfinite(pose.position.y()) ||
      !std::isfinite(pose.angle) || level_.BoxHitsWall(pose.position) ||
      !std::isfinite(distances_.At(pose.position))) {
    throw InputError("doom-myway: the player does not fit at (" +
                     std::to_string(pose.position.x()) + ", " + std::to_string(pose.position.y()) +
                     ")");
  }
  Pose start = pose;
  start.angle = std::fmod(std::fmod(pose.angle, 360.0) + 360.0, 360.0);
  StartAt(start);
  BeginEpisode();
}

void DoomWorld::StartAt(const Pose& pose) {
  player_ = PlayerState{};
  player_.position = pose.position;
  player_.angle = pose.angle;
  tics_ = 0;
  // Every slot holds the first frame, so the first observation is a still picture: drawn
  // once into the newest slot, copied to the others.
  newest_ = config_.frame_stack - 1;
  PushFrame();
  const uint8_t* first = &frames_[static_cast<size_t>(newest_) * frame_bytes_];
  for (int k = 0; k < newest_; ++k) {
    std::copy_n(first, frame_bytes_, &frames_[static_cast<size_t>(k) * frame_bytes_]);
  }
}

void DoomWorld::PushFrame() {
  // From the pose as a log keeps it, so that DoomObservationCodec rebuilds these bytes.
  renderer_.Render(RecordedPose(pose()), &frames_[static_cast<size_t>(newest_) * frame_bytes_]);
}

StepResult DoomWorld::DoStep(int action) {
  const Buttons& buttons = actions_[static_cast<size_t>(action)];
  const double before = distances_.At(player_.position);
  StepResult result;
  for (int t = 0; t < config_.action_repeat; ++t) {
    const TicResult tic = Tic(level_, buttons, player_);
    ++tics_;
    if (tic.vest) {
      result = {1.0f, Outcome::kGoal};
      break;
    }
    if (tics_ >= config_.timeout_tics) {
      result = {0.0f, Outcome::kTimeout};
      break;
    }
  }
  if (config_.reward == RewardKind::kDense) {
    result.reward +=
        static_cast<float>((before - distances_.At(player_.position)) / config_.dense_scale);
  }
  newest_ = (newest_ + 1) % config_.frame_stack;
  PushFrame();
  return result;
}

void DoomWorld::WriteObservation(float* map, float* /*features*/) const {
  const size_t pixels = static_cast<size_t>(config_.frame_width) * config_.frame_height;
  const size_t planes = config_.grey ? 1 : 3;
  for (int k = 0; k < config_.frame_stack; ++k) {
    const int slot = (newest_ + 1 + k) % config_.frame_stack;  // oldest first
    WriteFramePlanes(&frames_[static_cast<size_t>(slot) * frame_bytes_], pixels, config_.grey,
                     map + static_cast<size_t>(k) * planes * pixels);
  }
}

void DoomWorld::RecordEpisode(StateRecorder& /*out*/) const {}

void DoomWorld::RecordState(StateRecorder& out) const {
  const Pose p = RecordedPose(pose());
  out.Pose(static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
           static_cast<float>(p.angle));
}

}  // namespace rilo::env::doom
