#include "runner/heartbeat.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <system_error>
#include <tuple>

#include "common/error.h"
#include "common/file_util.h"
#include "common/logging.h"
#include "common/thread_name.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

std::string HostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// Write beside, then rename over: a reader sees the old status or the new one. No fsync: a
// heartbeat lost in a crash is of no use anyway.
void Replace(const fs::path& path, const std::string& data) {
  const fs::path temporary = path.string() + ".tmp";
  WriteStringToFile(temporary.string(), data);
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) throw IoError("cannot rename " + temporary.string() + ": " + error.message());
}

int RoleOrder(const std::string& role) {
  if (role == "learner") return 0;
  if (role == "discriminator") return 1;
  if (role == "actor") return 2;
  return 3;
}

}  // namespace

int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Heartbeat::Heartbeat(const fs::path& out, const std::string& name, RoleStatus identity, Fill fill,
                     std::chrono::milliseconds interval)
    : path_(out / "status" / (name + ".pb")),
      status_(std::move(identity)),
      fill_(std::move(fill)),
      interval_(interval) {
  std::error_code error;
  fs::create_directories(path_.parent_path(), error);
  if (error)
    throw IoError("cannot create " + path_.parent_path().string() + ": " + error.message());
  status_.set_pid(static_cast<int32_t>(::getpid()));
  status_.set_host(HostName());
  status_.set_started_unix_ms(NowUnixMs());
  status_.set_interval_ms(interval_.count());
  last_time_ = std::chrono::steady_clock::now();
  Write(false);  // throws: a folder that cannot take a status fails the role's start
  thread_ = std::thread([this] {
    NameThisThread("rilo-heartbeat");
    RateLimitedLog failures(RoleLogger(status_.role()), std::chrono::seconds(60));
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, interval_, [this] { return stop_; })) {
      try {
        Write(false);
      } catch (const std::exception& e) {
        failures.Warn("cannot write its status", e.what());
      }
    }
  });
}

Heartbeat::~Heartbeat() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  try {
    Write(true);
  } catch (const std::exception& e) {
    RoleLogger(status_.role())->warn("cannot write its last status: {}", e.what());
  }
}

void Heartbeat::Write(bool stopped) {
  if (fill_) fill_(&status_);
  const auto now = std::chrono::steady_clock::now();
  for (const Counter& counter : status_.counters()) {
    if (counter.name() != "env_steps") continue;
    const double seconds = std::chrono::duration<double>(now - last_time_).count();
    if (seconds > 0.05) {
      status_.set_states_per_s(static_cast<double>(counter.value() - last_steps_) / seconds);
      last_steps_ = counter.value();
      last_time_ = now;
    }
  }
  status_.set_heartbeat_unix_ms(NowUnixMs());
  status_.set_stopped(stopped);
  Replace(path_, status_.SerializeAsString());
}

const char* RoleStateName(RoleState state) {
  switch (state) {
    case RoleState::kLive:
      return "live";
    case RoleState::kUnresponsive:
      return "UNRESPONSIVE";
    case RoleState::kExited:
      return "exited";
    case RoleState::kKilled:
      return "KILLED";
  }
  return "?";
}

std::chrono::milliseconds UnresponsiveAfter(const RoleStatus& status) {
  return std::chrono::milliseconds(3 * std::max<int64_t>(status.interval_ms(), 100) + 1000);
}

std::vector<ObservedRole> ReadRoleStatuses(const fs::path& out, int64_t now_unix_ms) {
  std::vector<ObservedRole> roles;
  std::error_code error;
  const std::string host = HostName();
  for (const fs::directory_entry& entry : fs::directory_iterator(out / "status", error)) {
    if (entry.path().extension() != ".pb") continue;
    ObservedRole role;
    role.file = entry.path().string();
    try {
      if (!role.status.ParseFromString(ReadFileToString(role.file)) || role.status.role().empty()) {
        role.problem = "not a role status";
      }
    } catch (const IoError& e) {
      role.problem = e.what();  // removed between the listing and the read, unreadable
    }
    if (role.problem.empty()) {
      const RoleStatus& s = role.status;
      role.heartbeat_age_s = 1e-3 * static_cast<double>(now_unix_ms - s.heartbeat_unix_ms());
      const bool gone = s.host() == host && ::kill(s.pid(), 0) != 0 && errno == ESRCH;
      if (s.stopped()) {
        role.state = RoleState::kExited;
      } else if (gone) {
        role.state = RoleState::kKilled;
      } else if (role.heartbeat_age_s * 1000 > static_cast<double>(UnresponsiveAfter(s).count())) {
        role.state = RoleState::kUnresponsive;
      }
    }
    roles.push_back(std::move(role));
  }
  std::sort(roles.begin(), roles.end(), [](const ObservedRole& a, const ObservedRole& b) {
    const auto key = [](const ObservedRole& r) {
      return std::make_tuple(!r.problem.empty(), RoleOrder(r.status.role()), r.status.actor_id(),
                             r.file);
    };
    return key(a) < key(b);
  });
  return roles;
}

}  // namespace rilo::runner
