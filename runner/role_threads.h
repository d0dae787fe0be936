// Threads that each run one role's service (the actors of a fleet, the scorers of a pool):
// one that fails logs why, keeps the first failure, sets the shared stop flag for the others
// and runs the caller's failure callback; Join waits for all and rethrows that failure.
// Thread safety: Spawn and Join on one thread; the destructor joins (no rethrow).
#ifndef RILO_RUNNER_ROLE_THREADS_H_
#define RILO_RUNNER_ROLE_THREADS_H_

#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rilo::runner {

class RoleThreads {
 public:
  RoleThreads() = default;
  ~RoleThreads() { JoinThreads(); }
  RoleThreads(const RoleThreads&) = delete;
  RoleThreads& operator=(const RoleThreads&) = delete;

  // Runs `body` on a thread named `thread_name`; a failure is logged by `role`'s logger as
  // "WHO failed: why".
  void Spawn(const std::string& thread_name, const std::string& role, const std::string& who,
             std::atomic<bool>& stop, std::function<void()> body, std::function<void()> on_failure);
  void JoinThreads();
  // JoinThreads, then rethrows the first failure.
  void Join();

 private:
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::exception_ptr failure_;
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_ROLE_THREADS_H_
