// A role process's heartbeat: RUN/status/NAME.pb (a rilo.RoleStatus, proto/rilo/status.proto)
// rewritten atomically every `interval` from a thread of its own, with the role's identity
// (pid, host, incarnation, start time) and what `fill` reads of its counters; a last one marked
// `stopped` when the role ends by itself. `rilo status RUN` reads them (ReadRoleStatuses) and
// tells live roles from unresponsive, exited and killed ones. A heartbeat that cannot be
// written is logged (rate-limited) and tried again; it never stops the role.
// Thread safety: construct and destroy on one thread; `fill` runs on the heartbeat's thread and
// must read only what is safe from there (the services' atomic counters).
#ifndef RILO_RUNNER_HEARTBEAT_H_
#define RILO_RUNNER_HEARTBEAT_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rilo/status.pb.h"

namespace rilo::runner {

class Heartbeat {
 public:
  using Fill = std::function<void(RoleStatus*)>;

  // Writes the first status at once (throws IoError when <out>/status cannot be written),
  // then every `interval`. `identity` holds role, actor_id and incarnation; pid, host and the
  // times are filled in here. states_per_s comes from the "env_steps" counter.
  Heartbeat(const std::filesystem::path& out, const std::string& name, RoleStatus identity,
            Fill fill, std::chrono::milliseconds interval = std::chrono::milliseconds(1000));
  ~Heartbeat();  // the last status, marked stopped
  Heartbeat(const Heartbeat&) = delete;
  Heartbeat& operator=(const Heartbeat&) = delete;

 private:
  void Write(bool stopped);

  std::filesystem::path path_;
  RoleStatus status_;
  Fill fill_;
  std::chrono::milliseconds interval_;
  uint64_t last_steps_ = 0;
  std::chrono::steady_clock::time_point last_time_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

// How a reader sees a role from its status.
enum class RoleState {
  kLive,          // a heartbeat within the bound
  kUnresponsive,  // no heartbeat for longer than UnresponsiveAfter (stopped, or a hung host)
  kExited,        // ended by itself (its last status says stopped)
  kKilled,        // on this host, its pid is gone without a last status
};
const char* RoleStateName(RoleState state);

// A heartbeat older than this is unresponsive: three intervals and a second.
std::chrono::milliseconds UnresponsiveAfter(const RoleStatus& status);

struct ObservedRole {
  std::string file;
  std::string problem;  // why the file could not be read as a status ("" when it could)
  RoleStatus status;
  RoleState state = RoleState::kLive;
  double heartbeat_age_s = 0;
};

// Every RUN/status/*.pb with its state as of `now_unix_ms`: learner first, then the
// discriminator, then actors by id, then files that could not be read (with the problem).
std::vector<ObservedRole> ReadRoleStatuses(const std::filesystem::path& out, int64_t now_unix_ms);

// The current time in Unix milliseconds.
int64_t NowUnixMs();

}  // namespace rilo::runner

#endif  // RILO_RUNNER_HEARTBEAT_H_
