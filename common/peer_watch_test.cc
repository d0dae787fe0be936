#include "common/peer_watch.h"

#include <gtest/gtest.h>

#include <chrono>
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

}  // namespace
}  // namespace rilo
