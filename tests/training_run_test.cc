// A training run as a user drives it, in process (runner/training_run.h): resumes from a
// checkpoint far beyond the policy-lag bound train at once, every time. Each run has a
// watchdog that stops it after a deadline, so a livelock fails the test instead of hanging it.
#include "runner/training_run.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/file_util.h"
#include "runner/checkpoint_files.h"
#include "runner/deployment.h"
#include "runner/metrics_writer.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"
#include "tests/testing/temp_path.h"

namespace rilo {
namespace {

namespace fs = std::filesystem;

TrainConfig SmallConfig() {
  TrainConfig c = runner::DefaultTrainConfig();
  c.set_env("grid-f");
  c.set_moves("king");
  c.set_size(7);
  c.set_channels(4);
  c.set_norm_groups(2);
  c.set_hidden(16);
  c.set_batch_episodes(8);
  c.set_envs_per_actor(8);
  c.set_checkpoint_every(5);
  return c;
}

// Runs with a watchdog: `stop` is set when the run takes longer than `deadline`.
runner::TrainingSummary RunWithDeadline(const TrainConfig& config,
                                        const runner::TrainingRunOptions& options,
                                        std::chrono::seconds deadline, bool* timed_out) {
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(mutex);
    if (!done_cv.wait_for(lock, deadline, [&] { return done; })) stop.store(true);
  });
  // Ends the watchdog however RunTraining returns.
  struct Finish {
    std::function<void()> run;
    ~Finish() { run(); }
  } finish{[&] {
    {
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
    }
    done_cv.notify_one();
    watchdog.join();
  }};
  runner::TrainingSummary summary = runner::RunTraining(config, options, stop);
  *timed_out = stop.load();
  return summary;
}

class TrainingRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempPath(
        "run_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    log_ = std::fopen("/dev/null", "w");
    ASSERT_NE(log_, nullptr);
  }
  void TearDown() override {
    std::fclose(log_);
    fs::remove_all(dir_);
  }
  runner::TrainingRunOptions Options(bool resume) const {
    runner::TrainingRunOptions o;
    o.out = dir_;
    o.resume = resume;
    o.progress = false;
    o.log = log_;
    return o;
  }

  std::string dir_;
  std::FILE* log_ = nullptr;
};

// The learner's checkpoint is far beyond max_policy_lag: actors that acted on their own
// initial weights would send only stale episodes. Every resume must train at once.
TEST_F(TrainingRunTest, ResumesBeyondTheLagBoundTwentyTimes) {
  TrainConfig config = SmallConfig();
  config.set_max_policy_lag(2);
  config.set_env_steps(2500);
  bool timed_out = false;
  runner::TrainingSummary first =
      RunWithDeadline(config, Options(false), std::chrono::seconds(120), &timed_out);
  ASSERT_FALSE(timed_out);
  ASSERT_GT(first.version, 3 * config.max_policy_lag());
  int64_t version = first.version;
  uint64_t steps = first.env_steps;
  for (int i = 0; i < 20; ++i) {
    config.set_env_steps(steps + 300);
    const auto start = std::chrono::steady_clock::now();
    const runner::TrainingSummary s =
        RunWithDeadline(config, Options(true), std::chrono::seconds(60), &timed_out);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("resume %d from version %lld: %lld updates, %llu received, %llu stale, %.1f s\n", i,
                static_cast<long long>(version), static_cast<long long>(s.version - version),
                static_cast<unsigned long long>(s.received),
                static_cast<unsigned long long>(s.stale), seconds);
    ASSERT_FALSE(timed_out) << "resume " << i << " did not reach its budget: " << s.received
                            << " received, " << s.stale << " stale";
    EXPECT_FALSE(s.stopped);
    EXPECT_GT(s.version, version);
    EXPECT_GE(s.env_steps, steps + 300);
    // Actors act on the learner's weights from their first step: before the fix every episode
    // was stale; now only the odd long episode that outlives a few updates is.
    EXPECT_LE(s.stale * 4, s.received) << "resume " << i;
    version = s.version;
    steps = s.env_steps;
  }
}

TEST_F(TrainingRunTest, ASecondWriterIsRefusedWithThePidOfTheFirst) {
  const runner::RunFolderLock first(dir_);
  try {
    const runner::RunFolderLock second(dir_);
    FAIL() << "two locks on one run folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another rilo run (pid " +
                                         std::to_string(::getpid()) + ")"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TrainingRunTest, ResumeRefusesChangesToWhatTheRunIsAndKeepsItsConfig) {
  TrainConfig config = SmallConfig();
  config.set_env_steps(300);
  bool timed_out = false;
  RunWithDeadline(config, Options(false), std::chrono::seconds(120), &timed_out);
  ASSERT_FALSE(timed_out);
  const std::string stored = ReadFileToString(dir_ + "/config.pbtxt");
  TrainConfig changed = config;
  changed.set_moves("knight");
  changed.set_hidden(32);
  changed.set_env_steps(600);  // may change
  try {
    RunWithDeadline(changed, Options(true), std::chrono::seconds(60), &timed_out);
    FAIL() << "a resume changed the move style";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("moves: the run has \"king\", asked \"knight\""), std::string::npos) << m;
    EXPECT_NE(m.find("hidden: the run has 16, asked 32"), std::string::npos) << m;
    EXPECT_EQ(m.find("env_steps:"), std::string::npos) << m;
  }
  EXPECT_EQ(ReadFileToString(dir_ + "/config.pbtxt"), stored);
  // What may change, changes.
  TrainConfig longer = config;
  longer.set_env_steps(600);
  longer.set_checkpoint_every(2);
  const runner::TrainingSummary s =
      RunWithDeadline(longer, Options(true), std::chrono::seconds(60), &timed_out);
  EXPECT_GE(s.env_steps, 600u);
  EXPECT_NE(ReadFileToString(dir_ + "/config.pbtxt").find("checkpoint_every: 2"),
            std::string::npos);
}

// Two sessions of a run in one process within one second (a quick resume) each get an event
// file: the second used to find the first one's name taken and fail.
// A resumed session that writes other columns would put rows of another shape under the old
// header: refused, and the rows already there stay as they were.
TEST_F(TrainingRunTest, AResumeWithOtherMetricsColumnsIsRefused) {
  fs::create_directories(dir_);
  {
    runner::MetricsWriter first(dir_, {"loss", "d_loss"}, -1);
    first.Write(1, {0.5, std::numeric_limits<double>::quiet_NaN()});
    first.Flush();
  }
  const std::string before = ReadFileToString((fs::path(dir_) / "metrics.csv").string());
  EXPECT_NE(before.find("1,0.5,nan"), std::string::npos) << before;
  try {
    runner::MetricsWriter second(dir_, {"loss"}, 1);
    FAIL() << "resumed metrics.csv with other columns";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("step,loss,d_loss"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ReadFileToString((fs::path(dir_) / "metrics.csv").string()), before);
}

// A run from before columns were added resumes: its rows get "nan" where the new columns were
// not known yet, and the new rows follow under the new header.
TEST_F(TrainingRunTest, AResumeAddsNewColumnsToAnOlderMetricsFile) {
  fs::create_directories(dir_);
  {
    runner::MetricsWriter first(dir_, {"loss", "d_loss"}, -1);
    first.Write(1, {0.5, 0.75});
    first.Write(2, {0.25, 0.5});
    first.Flush();
  }
  {
    runner::MetricsWriter second(dir_, {"loss", "received", "d_loss", "lost"}, 2);
    second.Write(3, {0.125, 16, 0.25, 0});
    second.Flush();
  }
  EXPECT_EQ(ReadFileToString((fs::path(dir_) / "metrics.csv").string()),
            "step,loss,received,d_loss,lost\n1,0.5,nan,0.75,nan\n2,0.25,nan,0.5,nan\n"
            "3,0.125,16,0.25,0\n");
}

// A running job's metrics.csv shows each row as it is written, before any Flush.
TEST_F(TrainingRunTest, MetricsRowsReachTheFileAsTheyAreWritten) {
  fs::create_directories(dir_);
  runner::MetricsWriter writer(dir_, {"loss"}, -1);
  writer.Write(1, {0.5});
  EXPECT_EQ(ReadFileToString((fs::path(dir_) / "metrics.csv").string()), "step,loss\n1,0.5\n");
  writer.Write(2, {0.25});
  EXPECT_EQ(ReadFileToString((fs::path(dir_) / "metrics.csv").string()),
            "step,loss\n1,0.5\n2,0.25\n");
}

TEST_F(TrainingRunTest, SessionsInTheSameSecondEachGetAnEventFile) {
  fs::create_directories(dir_);
  const std::vector<std::string> columns = {"loss"};
  {
    runner::MetricsWriter first(dir_, columns, -1);
    first.Write(1, {0.5});
    first.Flush();
  }
  runner::MetricsWriter second(dir_, columns, 1);
  second.Write(2, {0.25});
  second.Flush();
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    files += entry.path().filename().string().rfind("events.out.tfevents.", 0) == 0;
  }
  EXPECT_EQ(files, 2);
}

// What a resume does with one role's checkpoints: the newest whole one that the role accepts;
// none at all is no error (the role may have written none yet); some but none loading is.
TEST_F(TrainingRunTest, RestoreTakesTheNewestCheckpointThatLoadsAndRefusesWhenNoneDoes) {
  const fs::path dir = fs::path(dir_) / "checkpoints";
  fs::create_directories(dir);
  std::FILE* warnings = log_;
  std::string loaded;
  auto accept_good = [&](const std::string& archive) {
    if (archive != "good") throw InputError("not a checkpoint of this role");
    loaded = archive;
  };
  EXPECT_TRUE(
      runner::RestoreNewestCheckpoint(dir, "disc", "discriminator", accept_good, warnings).empty());
  runner::WriteCheckpointFile(dir / runner::CheckpointFileName("disc", 3), "good");
  runner::WriteCheckpointFile(dir / runner::CheckpointFileName("disc", 7), "refused");
  WriteFileAtomically((dir / runner::CheckpointFileName("disc", 9)).string(), "torn");
  EXPECT_EQ(runner::RestoreNewestCheckpoint(dir, "disc", "discriminator", accept_good, warnings),
            dir / runner::CheckpointFileName("disc", 3));
  EXPECT_EQ(loaded, "good");
  fs::remove(dir / runner::CheckpointFileName("disc", 3));
  try {
    runner::RestoreNewestCheckpoint(dir, "disc", "discriminator", accept_good, warnings);
    FAIL() << "restored from checkpoints none of which loads";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("2 discriminator checkpoint(s)"), std::string::npos)
        << e.what();
  }
  // Another role's checkpoints in the folder are not this role's.
  EXPECT_TRUE(
      runner::RestoreNewestCheckpoint(dir, "ckpt", "learner", accept_good, warnings).empty());
}

// A writer SIGKILLed in the middle of a checkpoint leaves <name>.tmp.<pid> behind. A resume
// removes those of dead writers and keeps a live writer's (the other role may be writing).
TEST_F(TrainingRunTest, AResumeRemovesHalfWrittenCheckpointsOfDeadWritersOnly) {
  const fs::path dir = fs::path(dir_) / "checkpoints";
  fs::create_directories(dir);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // a pid that is gone
  const std::string ckpt = runner::CheckpointFileName("ckpt", 5);
  const fs::path dead = dir / (ckpt + ".tmp." + std::to_string(child));
  const fs::path live = dir / (ckpt + ".tmp." + std::to_string(::getpid()));
  const fs::path other_role =
      dir / (runner::CheckpointFileName("disc", 2) + ".tmp." + std::to_string(child));
  for (const fs::path& p : {dead, live, other_role}) WriteStringToFile(p.string(), "half");
  runner::WriteCheckpointFile(dir / runner::CheckpointFileName("ckpt", 4), "good");
  std::string loaded;
  runner::RestoreNewestCheckpoint(
      dir, "ckpt", "learner", [&](const std::string& archive) { loaded = archive; }, log_);
  EXPECT_EQ(loaded, "good");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_role));  // the discriminator's own resume deals with it
}

// A learner with no checkpoint to resume from is refused before the folder is touched.
TEST_F(TrainingRunTest, AResumeWithoutALearnerCheckpointIsRefused) {
  fs::create_directories(fs::path(dir_) / "checkpoints");
  WriteFileAtomically((fs::path(dir_) / "config.pbtxt").string(),
                      runner::FormatTrainConfig(SmallConfig()));
  const std::atomic<bool> stop{false};
  try {
    runner::RunTraining(SmallConfig(), Options(true), stop);
    FAIL() << "resumed without a checkpoint";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no learner checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::path(dir_) / "metrics.csv"));
}

TEST(DeploymentTest, EmptyEndpointsAreIpcSocketsInTheRunFolder) {
  TrainConfig c = SmallConfig();
  const runner::RoleEndpoints e = runner::ProcessEndpoints(c, "/tmp/run-a");
  EXPECT_EQ(e.trajectories, "ipc:///tmp/run-a/sockets/trajectories");
  EXPECT_EQ(e.weights, "ipc:///tmp/run-a/sockets/weights");
  EXPECT_EQ(e.learner_trajectories(), e.trajectories);  // no demos: no discriminator between
  EXPECT_EQ(e.peer_timeout, std::chrono::seconds(300));
  c.set_demos("/tmp/demos.tfrecord");
  const runner::RoleEndpoints imitation = runner::ProcessEndpoints(c, "/tmp/run-a");
  EXPECT_EQ(imitation.learner_trajectories(), "ipc:///tmp/run-a/sockets/scored_trajectories");
}

// With scorers the discriminator binds two endpoints more; they must differ from the others,
// and are not looked at without scorers.
TEST(DeploymentTest, TheScorersEndpointsDifferFromTheOthers) {
  TrainConfig c = SmallConfig();
  c.set_demos("/tmp/demos.tfrecord");
  c.set_discriminator_scorers(2);
  const runner::RoleEndpoints e = runner::ProcessEndpoints(c, "/tmp/run-s");
  EXPECT_EQ(e.scorers, 2);
  EXPECT_EQ(e.scoring, "ipc:///tmp/run-s/sockets/scoring");
  EXPECT_EQ(e.discriminator_weights, "ipc:///tmp/run-s/sockets/discriminator_weights");
  c.mutable_deployment()->set_discriminator_weights("ipc:///tmp/run-s/sockets/weights");
  try {
    runner::ProcessEndpoints(c, "/tmp/run-s");
    ADD_FAILURE() << "accepted D's weights on the learner's";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("must all differ"), std::string::npos) << error.what();
  }
  c.set_discriminator_scorers(0);
  EXPECT_EQ(runner::ProcessEndpoints(c, "/tmp/run-s").scorers, 0);
  c.clear_demos();
  c.set_discriminator_scorers(1);
  EXPECT_THROW(runner::ValidateTrainConfig(c), InputError);  // nothing to score
}

TEST(DeploymentTest, BadEndpointsAreRefusedNamingTheField) {
  auto refused = [](const std::function<void(Deployment*)>& set, const std::string& needle) {
    TrainConfig c = SmallConfig();
    set(c.mutable_deployment());
    try {
      runner::ProcessEndpoints(c, "/tmp/run-b");
      ADD_FAILURE() << "accepted: " << c.deployment().ShortDebugString();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused([](Deployment* d) { d->set_weights("inproc://w"); }, "deployment.weights");
  refused([](Deployment* d) { d->set_trajectories("tcp://host"); }, "tcp://HOST:PORT");
  refused([](Deployment* d) { d->set_trajectories("tcp://host:0"); }, "port 1-65535");
  refused([](Deployment* d) { d->set_weights("ipc://" + std::string(200, 'x')); },
          "the system allows 107");
  refused(
      [](Deployment* d) {
        d->set_weights("tcp://h:5000");
        d->set_trajectories("tcp://h:5000");
      },
      "the endpoints in use must all differ");
  refused([](Deployment* d) { d->set_peer_timeout_s(-1); }, "peer_timeout_s = -1");
  refused([](Deployment* d) { d->set_bind_host("tcp://*"); }, "deployment.bind_host");
  refused([](Deployment* d) { d->set_bind_host("eth0:5000"); }, "no port");
  TrainConfig ok = SmallConfig();
  ok.mutable_deployment()->set_trajectories("tcp://node1:5001");
  ok.mutable_deployment()->set_weights("tcp://node1:5002");
  EXPECT_EQ(runner::ProcessEndpoints(ok, "/tmp/run-b").weights, "tcp://node1:5002");
}

// A host name can be connected to but not bound: with bind_host the serving roles bind that
// interface on the endpoint's port, and everyone else still connects to the name.
TEST(DeploymentTest, BindHostReplacesTheHostOfTcpEndpointsOnly) {
  TrainConfig c = SmallConfig();
  c.mutable_deployment()->set_trajectories("tcp://node1:5001");
  c.mutable_deployment()->set_weights("ipc:///tmp/run-c/w");
  const runner::RoleEndpoints plain = runner::ProcessEndpoints(c, "/tmp/run-c");
  EXPECT_EQ(plain.BindAddress(plain.trajectories), "tcp://node1:5001");
  c.mutable_deployment()->set_bind_host("*");
  const runner::RoleEndpoints e = runner::ProcessEndpoints(c, "/tmp/run-c");
  EXPECT_EQ(e.trajectories, "tcp://node1:5001");  // what clients connect to is unchanged
  EXPECT_EQ(e.BindAddress(e.trajectories), "tcp://*:5001");
  EXPECT_EQ(e.BindAddress(e.weights), "ipc:///tmp/run-c/w");
  c.mutable_deployment()->set_bind_host("192.0.2.7");
  c.mutable_deployment()->set_weights("tcp://[fd00::1]:5002");
  const runner::RoleEndpoints v6 = runner::ProcessEndpoints(c, "/tmp/run-c");
  EXPECT_EQ(v6.BindAddress(v6.weights), "tcp://192.0.2.7:5002");
}

TEST(RunFolderTest, EveryResumableFieldIsAConfigField) {
  for (const std::string& name : runner::ResumableFields()) {
    EXPECT_NE(TrainConfig::descriptor()->FindFieldByName(name), nullptr) << name;
  }
}

}  // namespace
}  // namespace rilo
