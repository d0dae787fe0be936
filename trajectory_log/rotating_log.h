// A trajectory log that rotates: <dir>/<stem>-NNNNNN.tfrecord files, each a whole log of its
// own (a LogHeader, then trajectories), a new one begun once the current one has passed a size.
// Numbering continues after the highest file already in `dir`, so a resumed run appends new
// files and never replaces a recorded one. The roles record their streams with it
// (TrainConfig.record); `rilo replay` and `rilo log` read each file as any other log.
// Thread safety: one thread at a time.
#ifndef RILO_TRAJECTORY_LOG_ROTATING_LOG_H_
#define RILO_TRAJECTORY_LOG_ROTATING_LOG_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "trajectory_log/trajectory_log.h"

namespace rilo::trajlog {

class RotatingTrajectoryLog {
 public:
  // Creates `dir` if needed and the first file at once, so that a folder that cannot be
  // written fails here. Throws IoError.
  RotatingTrajectoryLog(std::filesystem::path dir, std::string stem, LogHeader header,
                        uint64_t max_file_bytes);
  ~RotatingTrajectoryLog();
  RotatingTrajectoryLog(const RotatingTrajectoryLog&) = delete;
  RotatingTrajectoryLog& operator=(const RotatingTrajectoryLog&) = delete;

  // Appends to the current file; one that has reached max_file_bytes is closed first and the
  // next begun. Throws IoError.
  void Append(const Trajectory& trajectory);
  // Flushes, fsyncs and closes the current file. Throws IoError.
  void Close();

  uint64_t trajectories() const { return trajectories_; }  // over all files of this object
  int files() const { return files_; }                     // begun by this object
  const std::filesystem::path& current_file() const { return current_; }

  // The file name of number `index`: "<stem>-000012.tfrecord".
  static std::string FileName(const std::string& stem, int index);

 private:
  void Begin();

  std::filesystem::path dir_;
  std::string stem_;
  LogHeader header_;
  uint64_t max_file_bytes_;
  int next_index_ = 0;
  int files_ = 0;
  uint64_t trajectories_ = 0;
  std::filesystem::path current_;
  std::unique_ptr<TrajectoryLogWriter> writer_;
};

}  // namespace rilo::trajlog

#endif  // RILO_TRAJECTORY_LOG_ROTATING_LOG_H_
