#include "common/logging.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "common/error.h"
#include "common/file_util.h"

namespace rilo {
namespace {

namespace fs = std::filesystem;

int CountOf(const std::string& text, const std::string& needle) {
  int n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// One log file for the whole binary: AddLogFile cannot be undone, so every test reads the
// lines of its own loggers from it.
const std::string& LogFile() {
  // Never destroyed, so that the exit handler below can still read it.
  static const std::string& path = *new std::string([] {
    const fs::path p =
        fs::temp_directory_path() / ("rilo_logging_test_" + std::to_string(::getpid()) + ".log");
    fs::remove(p);
    RoleLogger("log-before-file");  // a logger made before the file writes to it too
    AddLogFile(p.string());
    return p.string();
  }());
  static const bool removed_at_exit = std::atexit([] { fs::remove(LogFile()); }) == 0;
  (void)removed_at_exit;
  return path;
}

std::string Logged() {
  for (const auto& l : {"log-before-file", "log-levels", "log-flood", "log-fold"}) {
    RoleLogger(l)->flush();
  }
  return ReadFileToString(LogFile());
}

TEST(LoggingTest, EveryRoleLoggerWritesToTheLogFileWithItsName) {
  LogFile();
  RoleLogger("log-before-file")->warn("made before the file");
  const std::string text = Logged();
  EXPECT_NE(text.find("[log-before-file] [warning] made before the file"), std::string::npos)
      << text;
}

TEST(LoggingTest, TheLevelHoldsForEveryLogger) {
  LogFile();
  SetLogLevel("error");
  RoleLogger("log-levels")->warn("below the level");
  RoleLogger("log-levels")->error("at the level");
  SetLogLevel("info");
  RoleLogger("log-levels")->info("back at info");
  const std::string text = Logged();
  EXPECT_EQ(text.find("below the level"), std::string::npos) << text;
  EXPECT_NE(text.find("at the level"), std::string::npos) << text;
  EXPECT_NE(text.find("back at info"), std::string::npos) << text;
}

TEST(LoggingTest, AnUnknownLevelIsRefusedNamingTheAcceptedOnes) {
  try {
    SetLogLevel("verbose");
    FAIL() << "accepted an unknown level";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'verbose'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(LogLevelNames()), std::string::npos) << e.what();
  }
}

TEST(LoggingTest, AnUnopenableLogFileIsAnIoError) {
  // Below a regular file: no folder can be made there (spdlog makes missing folders).
  const std::string below_a_file = LogFile() + "/rilo.log";
  EXPECT_THROW(AddLogFile(below_a_file), IoError);
}

TEST(RateLimitedLogTest, AFloodIsOneLineWithEveryEventCounted) {
  LogFile();
  RateLimitedLog log(RoleLogger("log-flood"), std::chrono::hours(1));
  for (int i = 0; i < 1000; ++i) log.Warn("malformed message", "not an Envelope");
  log.Warn("rejected trajectory", "wrong shape");
  EXPECT_EQ(log.count("malformed message"), 1000u);
  EXPECT_EQ(log.count("rejected trajectory"), 1u);
  EXPECT_EQ(log.count("something else"), 0u);
  const std::string text = Logged();
  EXPECT_EQ(CountOf(text, "[log-flood] [warning] malformed message: not an Envelope"), 1) << text;
  EXPECT_EQ(CountOf(text, "[log-flood] [warning] rejected trajectory: wrong shape"), 1) << text;
}

TEST(RateLimitedLogTest, TheNextLineCountsWhatWasFoldedIntoIt) {
  LogFile();
  RateLimitedLog log(RoleLogger("log-fold"), std::chrono::milliseconds(50));
  for (int i = 0; i < 10; ++i) log.Warn("malformed message", "from tcp://10.0.0.9");
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  log.Warn("malformed message", "from tcp://10.0.0.9");
  const std::string text = Logged();
  EXPECT_EQ(CountOf(text, "[log-fold] [warning] malformed message"), 2) << text;
  EXPECT_NE(text.find("(9 more since the last such line)"), std::string::npos) << text;
}

}  // namespace
}  // namespace rilo
