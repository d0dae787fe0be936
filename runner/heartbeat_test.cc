#include "runner/heartbeat.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include "common/error.h"
#include "common/file_util.h"
#include "tests/testing/temp_path.h"

namespace rilo::runner {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

class HeartbeatTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::remove_all(dir_); }
  void TearDown() override { fs::remove_all(dir_); }

  // A status as a role on this host with `pid` would have written it `age_ms` ago.
  void WriteStatus(const std::string& name, const std::string& role, int actor_id, int pid,
                   int64_t age_ms, bool stopped) {
    RoleStatus s;
    s.set_role(role);
    s.set_actor_id(actor_id);
    s.set_pid(pid);
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    s.set_host(host);
    s.set_interval_ms(1000);
    s.set_heartbeat_unix_ms(NowUnixMs() - age_ms);
    s.set_stopped(stopped);
    fs::create_directories(fs::path(dir_) / "status");
    WriteStringToFile((fs::path(dir_) / "status" / (name + ".pb")).string(), s.SerializeAsString());
  }

  const std::string dir_ = testing::TempPath("heartbeat");
};

TEST_F(HeartbeatTest, BeatsWithTheCountersAndEndsStopped) {
  std::atomic<uint64_t> steps{0};
  {
    RoleStatus identity;
    identity.set_role("learner");
    Heartbeat heartbeat(
        dir_, "learner", identity,
        [&steps](RoleStatus* s) {
          s->clear_counters();
          Counter* c = s->add_counters();
          c->set_name("env_steps");
          c->set_value(steps.load());
          s->set_policy_version(42);
        },
        milliseconds(50));
    // The first status is there at once.
    std::vector<ObservedRole> roles = ReadRoleStatuses(dir_, NowUnixMs());
    ASSERT_EQ(roles.size(), 1u);
    EXPECT_EQ(roles[0].state, RoleState::kLive);
    EXPECT_EQ(roles[0].status.pid(), ::getpid());
    steps = 1000;
    std::this_thread::sleep_for(milliseconds(300));
    roles = ReadRoleStatuses(dir_, NowUnixMs());
    ASSERT_EQ(roles.size(), 1u);
    EXPECT_EQ(roles[0].state, RoleState::kLive);
    EXPECT_EQ(roles[0].status.counters(0).value(), 1000u);
    EXPECT_EQ(roles[0].status.policy_version(), 42);
    EXPECT_LT(roles[0].heartbeat_age_s, 0.25);
  }
  const std::vector<ObservedRole> roles = ReadRoleStatuses(dir_, NowUnixMs());
  ASSERT_EQ(roles.size(), 1u);
  EXPECT_EQ(roles[0].state, RoleState::kExited);
}

TEST_F(HeartbeatTest, EachStateIsToldAndTheRolesComeInOrder) {
  // A pid that is surely gone: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  WriteStatus("actor-3", "actor", 3, ::getpid(), 0, false);
  WriteStatus("actor-1", "actor", 1, static_cast<int>(child), 500, false);
  WriteStatus("discriminator", "discriminator", 0, ::getpid(), 10000, false);
  WriteStatus("learner", "learner", 0, ::getpid(), 20000, true);
  WriteStringToFile((fs::path(dir_) / "status" / "junk.pb").string(), "\xff\xff not a status");
  const std::vector<ObservedRole> roles = ReadRoleStatuses(dir_, NowUnixMs());
  ASSERT_EQ(roles.size(), 5u);
  EXPECT_EQ(roles[0].status.role(), "learner");
  EXPECT_EQ(roles[0].state, RoleState::kExited);  // a last status wins over its age
  EXPECT_EQ(roles[1].status.role(), "discriminator");
  EXPECT_EQ(roles[1].state, RoleState::kUnresponsive);  // 10 s without a beat, pid alive
  EXPECT_EQ(roles[2].status.actor_id(), 1);
  EXPECT_EQ(roles[2].state, RoleState::kKilled);  // its pid is gone, no last status
  EXPECT_EQ(roles[3].status.actor_id(), 3);
  EXPECT_EQ(roles[3].state, RoleState::kLive);
  EXPECT_NE(roles[4].problem, "");
  EXPECT_NE(roles[4].file.find("junk.pb"), std::string::npos);
}

TEST_F(HeartbeatTest, ARunFolderThatCannotTakeAStatusFailsTheStart) {
  WriteStringToFile(dir_, "a file where the run folder should be");
  RoleStatus identity;
  identity.set_role("actor");
  EXPECT_THROW(Heartbeat(dir_, "actor-0", identity, {}), IoError);
  fs::remove(dir_);
}

}  // namespace
}  // namespace rilo::runner
