#include "common/logging.h"

#include <mutex>

#include <spdlog/sinks/stdout_sinks.h>

namespace rilo {

std::shared_ptr<spdlog::logger> RoleLogger(const std::string& role) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (std::shared_ptr<spdlog::logger> existing = spdlog::get(role)) return existing;
  auto logger = spdlog::stderr_logger_mt(role);
  logger->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v");
  return logger;
}

}  // namespace rilo
