// Role loggers: one spdlog logger per role ("learner", "actor", "discriminator", "train"),
// writing "[time] [role] [level] message" to stderr, and to a log file where the process
// asks for one (a daemon's file in its run folder). Roles log what a user must hear about
// while they run (waiting for a peer, traffic they drop); results go to metrics and stdout.
// One level holds for every role logger, made before or after it is set.
// Thread safety: every function may be called from any thread; spdlog loggers are
// thread-safe. RateLimitedLog is used by one thread.
#ifndef RILO_COMMON_LOGGING_H_
#define RILO_COMMON_LOGGING_H_

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace rilo {

// The logger of `role`, made on first use and shared afterwards.
std::shared_ptr<spdlog::logger> RoleLogger(const std::string& role);

// The level names SetLogLevel accepts, as one line: "trace, debug, info, warn, error, off".
const char* LogLevelNames();
// Sets the level of every role logger; throws InputError naming `level` and the accepted ones.
void SetLogLevel(const std::string& level);

// Every role logger also writes to `path` (appended to; missing folders are made), from now on.
// Throws IoError when the file cannot be opened.
void AddLogFile(const std::string& path);

// A kind of event that can come in floods (malformed traffic from one bad client): the first
// is logged at once, then at most one line per kind per `interval`, which counts the events
// folded into it since the line before.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::shared_ptr<spdlog::logger> logger,
                          std::chrono::steady_clock::duration interval = std::chrono::seconds(10));
  // Logs "<kind>: <detail>" as a warning unless one for `kind` was logged within the interval.
  void Warn(const std::string& kind, const std::string& detail);
  // Events of `kind` so far, logged or folded.
  uint64_t count(const std::string& kind) const;

 private:
  struct Kind {
    std::chrono::steady_clock::time_point last;
    uint64_t folded = 0;
    uint64_t total = 0;
  };
  std::shared_ptr<spdlog::logger> logger_;
  std::chrono::steady_clock::duration interval_;
  std::map<std::string, Kind> kinds_;
};

}  // namespace rilo

#endif  // RILO_COMMON_LOGGING_H_
