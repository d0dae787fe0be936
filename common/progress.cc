#include "common/progress.h"

#include <unistd.h>

#include <cmath>

namespace rilo {

std::string FormatDuration(double seconds) {
  char buf[32];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) {
    std::snprintf(buf, sizeof buf, "%.1fs", seconds);
  } else if (seconds < 3600) {
    const auto s = static_cast<long>(seconds);
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    const auto s = static_cast<long>(seconds);
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  }
  return buf;
}

ProgressReporter::ProgressReporter(std::string label, uint64_t total, std::string unit,
                                   std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      out_(out),
      tty_(::isatty(::fileno(out)) != 0),
      interval_(tty_ ? std::chrono::milliseconds(200) : std::chrono::seconds(10)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

bool ProgressReporter::Due() const { return std::chrono::steady_clock::now() - last_ >= interval_; }

void ProgressReporter::Update(uint64_t done, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < interval_) return;
  last_ = now;
  Print(done, false, detail);
}

void ProgressReporter::Finish(uint64_t done, const std::string& detail) {
  Print(done, true, detail);
}

void ProgressReporter::Print(uint64_t done, bool final, const std::string& detail) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const uint64_t here = done > resumed_ ? done - resumed_ : 0;
  const double rate = elapsed > 0 ? static_cast<double>(here) / elapsed : 0.0;
  const double pct =
      total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
  std::string remaining;
  if (!final && rate > 0 && total_ > done) {
    remaining = ", ~" + FormatDuration(static_cast<double>(total_ - done) / rate) + " left";
  }
  std::fprintf(out_, "%s%s: %llu/%llu %s (%.1f%%), %.0f %s/s, %s elapsed%s%s%s%s", tty_ ? "\r" : "",
               label_.c_str(), static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total_), unit_.c_str(), pct, rate, unit_.c_str(),
               FormatDuration(elapsed).c_str(), remaining.c_str(), detail.empty() ? "" : ", ",
               detail.c_str(), tty_ && !final ? "\033[K" : "\n");
  std::fflush(out_);
}

}  // namespace rilo
