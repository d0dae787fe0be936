#include "cli/run_summary.h"

#include <cstdio>

namespace rilo::cli {

void PrintLearnerSummary(const runner::TrainingSummary& s, const std::string& prefix) {
  std::printf("%s%s after %llu env steps, %lld updates; v %.3f\n", prefix.c_str(),
              s.stopped ? "stopped" : "done", static_cast<unsigned long long>(s.env_steps),
              static_cast<long long>(s.version), s.success_rate);
  std::printf(
      "messages: %llu received, %llu malformed, %llu rejected, %llu stale, %llu lost, %llu "
      "duplicates, %llu reordered; %llu weight updates published\n",
      static_cast<unsigned long long>(s.received), static_cast<unsigned long long>(s.malformed),
      static_cast<unsigned long long>(s.rejected), static_cast<unsigned long long>(s.stale),
      static_cast<unsigned long long>(s.lost), static_cast<unsigned long long>(s.duplicates),
      static_cast<unsigned long long>(s.reordered), static_cast<unsigned long long>(s.published));
}

}  // namespace rilo::cli
