#include "runner/role_threads.h"

#include "common/logging.h"
#include "common/thread_name.h"

namespace rilo::runner {

void RoleThreads::Spawn(const std::string& thread_name, const std::string& role,
                        const std::string& who, std::atomic<bool>& stop, std::function<void()> body,
                        std::function<void()> on_failure) {
  threads_.emplace_back([this, thread_name, role, who, &stop, body = std::move(body),
                         on_failure = std::move(on_failure)] {
    NameThisThread(thread_name);
    try {
      body();
    } catch (const std::exception& e) {
      RoleLogger(role)->error("{} failed: {}", who, e.what());
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
      stop.store(true);
      if (on_failure) on_failure();
    }
  });
}

void RoleThreads::JoinThreads() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

void RoleThreads::Join() {
  JoinThreads();
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
}

}  // namespace rilo::runner
