#include "runner/stream_recorder.h"

#include <algorithm>
#include <exception>

#include "common/error.h"
#include "common/logging.h"
#include "runner/train_config.h"
#include "trajectory_log/state_record.h"

namespace rilo::runner {

std::unique_ptr<StreamRecorder> StreamRecorder::For(const TrainConfig& config,
                                                    const std::filesystem::path& out,
                                                    const std::string& stream,
                                                    const std::string& role) {
  if (std::find(config.record().begin(), config.record().end(), stream) == config.record().end()) {
    return nullptr;
  }
  return std::make_unique<StreamRecorder>(config, out, stream, role);
}

StreamRecorder::StreamRecorder(const TrainConfig& config, const std::filesystem::path& out,
                               std::string stream, const std::string& role)
    : stream_(std::move(stream)), role_(role) {
  const LogHeader header =
      trajlog::HeaderFor(EnvConfigOf(config), "rilo " + role + ": " + stream_, config.seed());
  log_ = std::make_unique<trajlog::RotatingTrajectoryLog>(
      out / "records", stream_, header, static_cast<uint64_t>(config.record_file_mib()) << 20);
  RoleLogger(role)->info("recording {} to {}", stream_, log_->current_file().string());
}

StreamRecorder::~StreamRecorder() { Close(); }

void StreamRecorder::Fail(const std::string& what) {
  RoleLogger(role_)->error(
      "recording {} stopped: {}; trajectories from now on are counted as unrecorded", stream_,
      what);
  log_.reset();
}

void StreamRecorder::Record(const TrajectoryMessage& message) {
  if (log_ == nullptr) {
    ++unrecorded_;
    return;
  }
  scratch_ = message.trajectory();
  scratch_.mutable_behaviour_log_probs()->Assign(message.behaviour_log_probs().begin(),
                                                 message.behaviour_log_probs().end());
  try {
    log_->Append(scratch_);
    ++recorded_;
  } catch (const std::exception& e) {
    ++unrecorded_;
    Fail(e.what());
  }
}

void StreamRecorder::Close() {
  if (closed_) return;
  closed_ = true;
  if (log_ != nullptr) {
    try {
      log_->Close();
      RoleLogger(role_)->info("recorded {} trajectories of {} in {} file(s), the last {}",
                              recorded_.load(), stream_, log_->files(),
                              log_->current_file().string());
    } catch (const std::exception& e) {
      Fail(e.what());
    }
    log_.reset();
  }
  if (unrecorded_.load() > 0) {
    RoleLogger(role_)->warn("{} trajectories of {} were not recorded (see the error above)",
                            unrecorded_.load(), stream_);
  }
}

std::function<void(const TrajectoryMessage&)> StreamRecorder::Callback(StreamRecorder* recorder) {
  if (recorder == nullptr) return {};
  return [recorder](const TrajectoryMessage& message) { recorder->Record(message); };
}

}  // namespace rilo::runner
