// Progress display for long jobs: "label: done/total (pct) rate/s elapsed, ~remaining left".
// On a terminal it redraws one line at most every 0.2 s; otherwise (logs, CI) it prints a new
// line at most every 10 s. Not thread-safe: call from the thread doing the work.
#ifndef RILO_COMMON_PROGRESS_H_
#define RILO_COMMON_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace rilo {

class ProgressReporter {
 public:
  ProgressReporter(std::string label, uint64_t total, std::string unit, std::FILE* out = stderr);
  // Cheap when nothing is due: one clock read. `detail` is appended to the line.
  void Update(uint64_t done, const std::string& detail = {});
  // Prints the final line (always).
  void Finish(uint64_t done, const std::string& detail = {});
  // Whether the next Update would print (to skip building an expensive detail).
  bool Due() const;
  // For work that continues an earlier run: `done` was reached before this reporter started,
  // so the rate and the time left count only what is done from here.
  void ResumeFrom(uint64_t done) { resumed_ = done; }

 private:
  void Print(uint64_t done, bool final, const std::string& detail);

  std::string label_;
  uint64_t total_;
  uint64_t resumed_ = 0;
  std::string unit_;
  std::FILE* out_;
  bool tty_;
  std::chrono::steady_clock::duration interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
};

// "1h02m", "3m05s", "12.3s": durations for people.
std::string FormatDuration(double seconds);

}  // namespace rilo

#endif  // RILO_COMMON_PROGRESS_H_
