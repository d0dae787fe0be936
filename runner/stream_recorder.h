// One recorded stream of a role (TrainConfig.record): every trajectory the role hands it goes
// to <out>/records/<stream>-NNNNNN.tfrecord, rotating past record_file_mib, with the actor's
// behaviour log-probabilities kept in the record so that `rilo replay` can feed it to a
// learner. The discriminator records learner_trajectories when the run imitates, else the
// learner does; the learner records scored_trajectories.
// Recording never stops training: a write that fails (a full disk) is logged once, recording
// of the stream ends, and each trajectory not recorded after that is counted.
// Thread safety: Record and Close from one thread (the service's); the counts from any.
#ifndef RILO_RUNNER_STREAM_RECORDER_H_
#define RILO_RUNNER_STREAM_RECORDER_H_

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "rilo/messages.pb.h"
#include "rilo/train_config.pb.h"
#include "trajectory_log/rotating_log.h"

namespace rilo::runner {

class StreamRecorder {
 public:
  // Null when `config` does not record `stream`; else the recorder, its first file begun
  // (throws IoError when <out>/records cannot be written). `role` names the producer.
  static std::unique_ptr<StreamRecorder> For(const TrainConfig& config,
                                             const std::filesystem::path& out,
                                             const std::string& stream, const std::string& role);

  StreamRecorder(const TrainConfig& config, const std::filesystem::path& out, std::string stream,
                 const std::string& role);
  ~StreamRecorder();  // closes
  StreamRecorder(const StreamRecorder&) = delete;
  StreamRecorder& operator=(const StreamRecorder&) = delete;

  void Record(const TrajectoryMessage& message);
  // Flushes and closes the current file and logs what was recorded (a failure as Record's
  // are). Trajectories recorded after it are counted as unrecorded.
  void Close();

  uint64_t recorded() const { return recorded_.load(); }
  uint64_t unrecorded() const { return unrecorded_.load(); }  // after a write failed
  const std::string& stream() const { return stream_; }

  // A callback for the service configs' `record` that feeds `recorder` (empty for null).
  static std::function<void(const TrajectoryMessage&)> Callback(StreamRecorder* recorder);

 private:
  void Fail(const std::string& what);

  std::string stream_;
  std::string role_;
  std::unique_ptr<trajlog::RotatingTrajectoryLog> log_;  // null once a write failed
  Trajectory scratch_;
  bool closed_ = false;
  std::atomic<uint64_t> recorded_{0};
  std::atomic<uint64_t> unrecorded_{0};
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_STREAM_RECORDER_H_
