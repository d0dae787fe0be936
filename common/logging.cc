#include "common/logging.h"

#include <mutex>
#include <vector>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>

#include "common/error.h"

namespace rilo {
namespace {

constexpr const char* kPattern = "[%Y-%m-%d %H:%M:%S.%e] [%n] [%l] %v";

// What every role logger shares: the level and the extra sinks, applied to loggers made later.
struct Shared {
  std::mutex mutex;
  spdlog::level::level_enum level = spdlog::level::info;
  std::vector<spdlog::sink_ptr> files;
  std::vector<std::shared_ptr<spdlog::logger>> loggers;
};

Shared& State() {
  static Shared* state = new Shared;  // never destroyed: loggers may log during exit
  return *state;
}

}  // namespace

std::shared_ptr<spdlog::logger> RoleLogger(const std::string& role) {
  Shared& s = State();
  const std::lock_guard<std::mutex> lock(s.mutex);
  for (const std::shared_ptr<spdlog::logger>& l : s.loggers) {
    if (l->name() == role) return l;
  }
  std::vector<spdlog::sink_ptr> sinks = {std::make_shared<spdlog::sinks::stderr_sink_mt>()};
  sinks.insert(sinks.end(), s.files.begin(), s.files.end());
  auto logger = std::make_shared<spdlog::logger>(role, sinks.begin(), sinks.end());
  logger->set_pattern(kPattern);
  logger->set_level(s.level);
  logger->flush_on(spdlog::level::trace);  // few lines, and none lost to a crash
  s.loggers.push_back(logger);
  return logger;
}

const char* LogLevelNames() { return "trace, debug, info, warn, error, off"; }

void SetLogLevel(const std::string& level) {
  static const std::map<std::string, spdlog::level::level_enum> kLevels = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},
      {"info", spdlog::level::info},   {"warn", spdlog::level::warn},
      {"error", spdlog::level::err},   {"off", spdlog::level::off}};
  const auto it = kLevels.find(level);
  if (it == kLevels.end()) {
    throw InputError("log level '" + level + "' is unknown; accepted: " + LogLevelNames());
  }
  Shared& s = State();
  const std::lock_guard<std::mutex> lock(s.mutex);
  s.level = it->second;
  for (const std::shared_ptr<spdlog::logger>& l : s.loggers) l->set_level(s.level);
}

void AddLogFile(const std::string& path) {
  spdlog::sink_ptr file;
  try {
    file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/false);
  } catch (const spdlog::spdlog_ex& e) {
    throw IoError("cannot open the log file " + path + ": " + e.what());
  }
  file->set_pattern(kPattern);
  Shared& s = State();
  const std::lock_guard<std::mutex> lock(s.mutex);
  s.files.push_back(file);
  for (const std::shared_ptr<spdlog::logger>& l : s.loggers) l->sinks().push_back(file);
}

RateLimitedLog::RateLimitedLog(std::shared_ptr<spdlog::logger> logger,
                               std::chrono::steady_clock::duration interval)
    : logger_(std::move(logger)), interval_(interval) {}

void RateLimitedLog::Warn(const std::string& kind, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  Kind& k = kinds_[kind];
  ++k.total;
  if (k.total > 1 && now - k.last < interval_) {
    ++k.folded;
    return;
  }
  if (k.folded > 0) {
    logger_->warn("{}: {} ({} more since the last such line)", kind, detail, k.folded);
  } else {
    logger_->warn("{}: {}", kind, detail);
  }
  k.last = now;
  k.folded = 0;
}

uint64_t RateLimitedLog::count(const std::string& kind) const {
  const auto it = kinds_.find(kind);
  return it == kinds_.end() ? 0 : it->second.total;
}

}  // namespace rilo
