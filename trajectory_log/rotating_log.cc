#include "trajectory_log/rotating_log.h"

#include <chrono>
#include <cstdio>
#include <system_error>

#include "common/error.h"

namespace rilo::trajlog {
namespace fs = std::filesystem;
namespace {

constexpr const char* kExtension = ".tfrecord";

// The number of "<stem>-NNNNNN.tfrecord", or -1 for any other name.
int IndexOf(const std::string& name, const std::string& stem) {
  const std::string prefix = stem + "-";
  if (name.size() != prefix.size() + 6 + std::char_traits<char>::length(kExtension) ||
      name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(prefix.size() + 6, std::string::npos, kExtension) != 0) {
    return -1;
  }
  int index = 0;
  for (size_t i = prefix.size(); i < prefix.size() + 6; ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    index = index * 10 + (name[i] - '0');
  }
  return index;
}

}  // namespace

std::string RotatingTrajectoryLog::FileName(const std::string& stem, int index) {
  char number[16];
  std::snprintf(number, sizeof number, "%06d", index);
  return stem + "-" + number + kExtension;
}

RotatingTrajectoryLog::RotatingTrajectoryLog(fs::path dir, std::string stem, LogHeader header,
                                             uint64_t max_file_bytes)
    : dir_(std::move(dir)),
      stem_(std::move(stem)),
      header_(std::move(header)),
      max_file_bytes_(max_file_bytes) {
  std::error_code error;
  fs::create_directories(dir_, error);
  if (error) throw IoError("cannot create " + dir_.string() + ": " + error.message());
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_, error)) {
    const int index = IndexOf(entry.path().filename().string(), stem_);
    if (index >= next_index_) next_index_ = index + 1;
  }
  if (error) throw IoError("cannot list " + dir_.string() + ": " + error.message());
  Begin();
}

RotatingTrajectoryLog::~RotatingTrajectoryLog() = default;  // the writer closes itself

void RotatingTrajectoryLog::Begin() {
  if (next_index_ > 999999) {
    throw IoError(dir_.string() + " holds " + stem_ + " files up to number 999999; no more fit");
  }
  current_ = dir_ / FileName(stem_, next_index_++);
  header_.set_created_unix_ms(std::chrono::duration_cast<std::chrono::milliseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count());
  writer_ = std::make_unique<TrajectoryLogWriter>(current_.string(), header_);
  ++files_;
}

void RotatingTrajectoryLog::Append(const Trajectory& trajectory) {
  if (writer_ == nullptr || writer_->bytes() >= max_file_bytes_) {
    if (writer_ != nullptr) writer_->Close();
    writer_.reset();
    Begin();
  }
  writer_->Append(trajectory);
  ++trajectories_;
}

void RotatingTrajectoryLog::Close() {
  if (writer_ == nullptr) return;
  writer_->Close();
  writer_.reset();
}

}  // namespace rilo::trajlog
