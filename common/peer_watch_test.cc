#include "common/peer_watch.h"

#include <gtest/gtest.h>

#include <spdlog/sinks/ringbuffer_sink.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include "common/error.h"
#include "common/logging.h"

namespace rilo {
namespace {

using std::chrono::milliseconds;

TEST(PeerWatchTest, GivesUpAfterTheTimeoutNamingWhatItWaitedFor) {
  PeerWatch watch(RoleLogger("peer-watch-test"), "the learner's weights at ipc:///tmp/w",
                  milliseconds(30), milliseconds(0));
  watch.Check();  // within the timeout: nothing
  std::this_thread::sleep_for(milliseconds(50));
  try {
    watch.Check();
    FAIL() << "no PeerLost after the timeout";
  } catch (const PeerLost& e) {
    EXPECT_NE(std::string(e.what()).find("waiting for the learner's weights at ipc:///tmp/w"),
              std::string::npos)
        << e.what();
  }
}

TEST(PeerWatchTest, HearingFromThePeerStartsTheWaitAgain) {
  PeerWatch watch(RoleLogger("peer-watch-test"), "trajectories", milliseconds(60), milliseconds(0));
  for (int i = 0; i < 6; ++i) {
    std::this_thread::sleep_for(milliseconds(20));
    watch.Heard();
    EXPECT_NO_THROW(watch.Check());  // 120 ms in all, but never 60 ms of silence
  }
  EXPECT_LT(watch.waited(), milliseconds(60));
}

TEST(PeerWatchTest, AZeroTimeoutWaitsForever) {
  PeerWatch watch(RoleLogger("peer-watch-test"), "trajectories", milliseconds(0), milliseconds(0));
  std::this_thread::sleep_for(milliseconds(20));
  EXPECT_NO_THROW(watch.Check());
}

// The notices of one wait come at growing gaps: at a 10 ms notice, 100 ms of waiting logs
// after 10, 30 and 70 ms (gaps 10, 20, 40), where a fixed gap logs ten times.
TEST(PeerWatchTest, NoticesOfOneWaitComeAtGrowingGaps) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(100);
  auto logger = std::make_shared<spdlog::logger>("peer-watch-notices", sink);
  PeerWatch watch(logger, "trajectories", milliseconds(0), milliseconds(10));
  const auto start = PeerWatch::Clock::now();
  while (PeerWatch::Clock::now() - start < milliseconds(100)) {
    watch.Check();
    std::this_thread::sleep_for(milliseconds(1));
  }
  const std::vector<std::string> lines = sink->last_formatted();
  EXPECT_GE(lines.size(), 2u);
  EXPECT_LE(lines.size(), 4u);
  for (const std::string& line : lines) {
    EXPECT_NE(line.find("still waiting for trajectories"), std::string::npos) << line;
  }

  // Hearing from the peer starts the gaps again from the notice.
  watch.Heard();
  std::this_thread::sleep_for(milliseconds(12));
  watch.Check();
  EXPECT_EQ(sink->last_formatted().size(), lines.size() + 1);
}

}  // namespace
}  // namespace rilo
