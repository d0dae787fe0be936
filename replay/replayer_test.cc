#include "replay/replayer.h"

#include <pthread.h>
#include <signal.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/file_util.h"
#include "rilo/messages.pb.h"
#include "tests/testing/pacing_trajectory.h"
#include "tests/testing/temp_path.h"
#include "trajectory_log/trajectory_log.h"
#include "transport/envelope.h"

namespace rilo::replay {
namespace {

namespace fs = std::filesystem;
using ::google::protobuf::util::MessageDifferencer;
using std::chrono::milliseconds;

LogHeader Header(const std::string& moves = "4-way") {
  return trajlog::MakeHeader("grid-f", moves, "replayer_test", testing::kPacingMapSize, 25, 1);
}

// Writes trajectories of lengths 1, 2, ..., count (policy versions 100 + i); returns each
// record's end offset in the file.
std::vector<uint64_t> WriteLog(const std::string& path, int count,
                               const std::string& moves = "4-way") {
  trajlog::TrajectoryLogWriter writer(path, Header(moves));
  std::vector<uint64_t> ends;
  for (int i = 1; i <= count; ++i) {
    Trajectory t = testing::PacingTrajectory(i);
    t.set_policy_version(100 + i);
    writer.Append(t);
    ends.push_back(writer.bytes());
  }
  writer.Close();
  return ends;
}

// A receiver bound at `endpoint` that collects every trajectory message.
class Receiver {
 public:
  Receiver(zmq::context_t& context, const std::string& endpoint)
      : socket_(transport::MakeSocket(context, zmq::socket_type::pull)) {
    transport::Bind(socket_, endpoint);
  }
  // Receives until `count` arrived or nothing came for `quiet`.
  std::vector<TrajectoryMessage> Take(size_t count, milliseconds quiet = milliseconds(1500)) {
    std::vector<TrajectoryMessage> out;
    socket_.set(zmq::sockopt::rcvtimeo, static_cast<int>(quiet.count()));
    transport::ReceiveCounters counters;
    Envelope envelope;
    while (out.size() < count) {
      std::optional<zmq::message_t> frame = transport::ReceiveFrame(socket_, &counters);
      if (!frame) break;
      EXPECT_EQ(transport::ParseEnvelope(*frame, Envelope::kTrajectory, &envelope), "");
      out.push_back(envelope.trajectory());
    }
    return out;
  }

 private:
  zmq::socket_t socket_;
};

class ReplayerTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::create_directories(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (fs::path(dir_) / name).string(); }
  ReplayConfig Config(std::vector<std::string> logs) const {
    ReplayConfig c;
    c.logs = std::move(logs);
    c.endpoint = "inproc://replay-test";
    c.peer_timeout = milliseconds(2000);
    return c;
  }

  const std::string dir_ = testing::TempPath("replayer");
  zmq::context_t context_;
};

TEST_F(ReplayerTest, SendsEveryTrajectoryOnceInOrderAsOneStampedSender) {
  WriteLog(Path("a.tfrecord"), 20);
  WriteLog(Path("b.tfrecord"), 5);
  Receiver receiver(context_, "inproc://replay-test");
  Replayer replayer(context_, Config({Path("a.tfrecord"), Path("b.tfrecord")}));
  const std::atomic<bool> stop{false};
  const ReplaySummary summary = replayer.Run(stop);
  EXPECT_EQ(summary.sent, 25u);
  EXPECT_EQ(summary.passes, 1u);
  EXPECT_EQ(summary.confirmed, -1);
  EXPECT_FALSE(summary.stopped);
  EXPECT_EQ(summary.peer_lost, "");
  ASSERT_EQ(summary.logs.size(), 2u);
  EXPECT_EQ(summary.logs[0].trajectories, 20u);
  EXPECT_EQ(summary.skipped(), 0u);

  const std::vector<TrajectoryMessage> got = receiver.Take(100, milliseconds(300));
  ASSERT_EQ(got.size(), 25u);
  for (size_t i = 0; i < got.size(); ++i) {
    const int length = i < 20 ? static_cast<int>(i) + 1 : static_cast<int>(i) - 19;
    Trajectory expected = testing::PacingTrajectory(length);
    expected.set_policy_version(100 + length);  // recorded versions are kept without weights
    expected.clear_behaviour_log_probs();       // they travel in the message
    EXPECT_TRUE(MessageDifferencer::Equals(got[i].trajectory(), expected)) << i;
    EXPECT_EQ(got[i].behaviour_log_probs_size(), length);
    EXPECT_EQ(got[i].stamp().actor_id(), 1000);
    EXPECT_EQ(got[i].stamp().sequence(), i);
    EXPECT_EQ(got[i].stamp().incarnation(), got[0].stamp().incarnation());
  }
}

// A log cut at a random offset and with a random bit flipped after its header replays exactly
// its undamaged records, whatever the damage.
TEST_F(ReplayerTest, ADamagedLogReplaysExactlyItsWholeRecords) {
  const std::string clean = Path("clean.tfrecord");
  const std::vector<uint64_t> ends = WriteLog(clean, 20);
  const std::string bytes = ReadFileToString(clean);
  // Record i spans [starts[i], ends[i]); the first starts where the header ends.
  std::vector<uint64_t> starts = {
      trajlog::TrajectoryLogWriter(Path("probe.tfrecord"), Header()).bytes()};
  starts.insert(starts.end(), ends.begin(), ends.end() - 1);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 25; ++trial) {
    const uint64_t cut = starts.front() + rng() % (bytes.size() - starts.front() + 1);
    std::string damaged = bytes.substr(0, cut);
    const uint64_t flip = starts.front() + rng() % (bytes.size() - starts.front());
    if (flip < damaged.size())
      damaged[flip] = static_cast<char>(damaged[flip] ^ (1 << (rng() % 8)));
    const std::string path = Path("damaged.tfrecord");
    WriteStringToFile(path, damaged);
    std::set<int> expected;  // lengths of the records wholly before the cut, the flip outside
    for (size_t i = 0; i < ends.size(); ++i) {
      const bool flipped = flip >= starts[i] && flip < ends[i] && flip < cut;
      if (ends[i] <= cut && !flipped) expected.insert(static_cast<int>(i) + 1);
    }
    // An endpoint per trial: a closed socket's inproc name is freed only later.
    ReplayConfig config = Config({path});
    config.endpoint = "inproc://replay-test-" + std::to_string(trial);
    Receiver receiver(context_, config.endpoint);
    Replayer replayer(context_, config);
    const std::atomic<bool> stop{false};
    const ReplaySummary summary = replayer.Run(stop);
    std::set<int> got;
    // As many as expected (an extra one would show in `sent`).
    for (const TrajectoryMessage& m : receiver.Take(expected.size(), milliseconds(500))) {
      got.insert(m.trajectory().actions_size());
    }
    EXPECT_EQ(got, expected) << "cut at " << cut << " of " << bytes.size() << ", bit flipped at "
                             << flip;
    EXPECT_EQ(summary.sent, got.size());
    // A log that lost records says so.
    if (expected.size() < ends.size()) {
      EXPECT_NE(summary.logs[0].damage, "") << "cut at " << cut;
    }
  }
}

TEST_F(ReplayerTest, RateSpacesTheSendsAndLoopGoesOnUntilStopped) {
  WriteLog(Path("a.tfrecord"), 10);
  Receiver receiver(context_, "inproc://replay-test");
  ReplayConfig config = Config({Path("a.tfrecord")});
  config.rate = 200;
  config.loop = true;
  Replayer replayer(context_, config);
  std::atomic<bool> stop{false};
  ReplaySummary summary;
  std::thread run([&] { summary = replayer.Run(stop); });
  const std::vector<TrajectoryMessage> got = receiver.Take(25, milliseconds(2000));
  stop.store(true);
  run.join();
  ASSERT_EQ(got.size(), 25u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].stamp().sequence(), i);
    EXPECT_EQ(got[i].trajectory().actions_size(), static_cast<int>(i % 10) + 1);
  }
  EXPECT_TRUE(summary.stopped);
  EXPECT_GE(summary.passes, 2u);
  // 25 sends at 200/s cannot take less than 24 intervals of 5 ms.
  EXPECT_GE(summary.seconds, 0.12);
}

zmq::socket_t BoundPublisher(zmq::context_t& context) {
  zmq::socket_t pub = transport::MakeSocket(context, zmq::socket_type::pub);
  transport::Bind(pub, "inproc://replay-weights");
  return pub;
}

// A stand-in for the learner: takes what `receiver` gets and publishes version 7 every 20 ms,
// with the receipt of what it took when told to `confirm`. It binds before the replayer
// connects, as the learner does (a CONFLATE subscriber that connects to an inproc endpoint
// before its bind hears nothing: libzmq).
class FakeLearnerWeights {
 public:
  FakeLearnerWeights(zmq::context_t& context, Receiver* receiver, bool confirm)
      : pub_(BoundPublisher(context)), thread_([this, receiver, confirm] {
          zmq::socket_t& pub = pub_;
          Envelope envelope;
          envelope.set_protocol_version(PROTOCOL_VERSION_1);
          envelope.mutable_policy_update()->set_version(7);
          std::string bytes;
          while (!stop_.load()) {
            for (const TrajectoryMessage& m : receiver->Take(1000, milliseconds(20))) {
              received_.push_back(m);
            }
            PolicyUpdate* update = envelope.mutable_policy_update();
            update->clear_receipts();
            if (confirm && !received_.empty()) {
              Receipt* r = update->add_receipts();
              r->set_actor_id(received_.back().stamp().actor_id());
              r->set_incarnation(received_.back().stamp().incarnation());
              r->set_next_sequence(received_.back().stamp().sequence() + 1);
            }
            envelope.SerializeToString(&bytes);
            transport::SendFrame(pub, bytes);
          }
        }) {}
  ~FakeLearnerWeights() { Stop(); }
  const std::vector<TrajectoryMessage>& Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    return received_;
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<TrajectoryMessage> received_;
  zmq::socket_t pub_;  // bound by the constructor, then used by the thread only
  std::thread thread_;
};

TEST_F(ReplayerTest, WithTheWeightsItStampsTheCurrentVersionAndWaitsForEveryReceipt) {
  WriteLog(Path("a.tfrecord"), 20);
  Receiver receiver(context_, "inproc://replay-test");
  FakeLearnerWeights learner(context_, &receiver, /*confirm=*/true);
  ReplayConfig config = Config({Path("a.tfrecord")});
  config.weights_endpoint = "inproc://replay-weights";
  config.max_in_flight = 8;
  Replayer replayer(context_, config);
  const std::atomic<bool> stop{false};
  const ReplaySummary summary = replayer.Run(stop);
  const std::vector<TrajectoryMessage>& got = learner.Stop();
  EXPECT_EQ(summary.sent, 20u);
  EXPECT_EQ(summary.confirmed, 20);
  EXPECT_EQ(summary.policy_version, 7);
  ASSERT_EQ(got.size(), 20u);
  for (const TrajectoryMessage& m : got) EXPECT_EQ(m.trajectory().policy_version(), 7);
}

TEST_F(ReplayerTest, ALearnerThatNeverConfirmsStopsItAtTheInFlightBound) {
  WriteLog(Path("a.tfrecord"), 20);
  Receiver receiver(context_, "inproc://replay-test");
  FakeLearnerWeights learner(context_, &receiver, /*confirm=*/false);
  ReplayConfig config = Config({Path("a.tfrecord")});
  config.weights_endpoint = "inproc://replay-weights";
  config.max_in_flight = 8;
  config.peer_timeout = milliseconds(500);
  Replayer replayer(context_, config);
  const std::atomic<bool> stop{false};
  const ReplaySummary summary = replayer.Run(stop);
  EXPECT_NE(summary.peer_lost.find("8 trajectories unconfirmed"), std::string::npos)
      << summary.peer_lost;
  EXPECT_EQ(summary.sent, 8u);
  EXPECT_EQ(summary.confirmed, 0);
  EXPECT_EQ(learner.Stop().size(), 8u);
}

extern "C" void IgnoreSignal(int) {}

// Ctrl-C arrives while the replayer waits on the learner's weights: the wait is interrupted
// (EINTR), and Run must end as stopped, not fail with "Interrupted system call".
TEST_F(ReplayerTest, ASignalDuringAWaitStopsItCleanly) {
  WriteLog(Path("a.tfrecord"), 3);
  zmq::socket_t silent = BoundPublisher(context_);  // bound, never publishes
  ReplayConfig config = Config({Path("a.tfrecord")});
  config.weights_endpoint = "inproc://replay-weights";
  config.peer_timeout = milliseconds(0);
  Replayer replayer(context_, config);
  struct sigaction action = {};
  action.sa_handler = IgnoreSignal;  // no SA_RESTART: the wait returns EINTR
  struct sigaction previous = {};
  ::sigaction(SIGUSR1, &action, &previous);
  std::atomic<bool> stop{false};
  std::atomic<bool> done{false};
  ReplaySummary summary;
  std::string failure;
  std::thread run([&] {
    try {
      summary = replayer.Run(stop);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    done.store(true);
  });
  for (int i = 0; i < 20 && !done.load(); ++i) {
    ::pthread_kill(run.native_handle(), SIGUSR1);
    std::this_thread::sleep_for(milliseconds(15));
  }
  stop.store(true);
  run.join();
  ::sigaction(SIGUSR1, &previous, nullptr);
  EXPECT_EQ(failure, "");
  EXPECT_TRUE(summary.stopped);
  EXPECT_EQ(summary.sent, 0u);
}

// Without weights, what a slow receiver has not read when the replayer disconnects is lost
// (libzmq drops a closed peer's queue); staying connected for hold_after_send lets it read all.
TEST_F(ReplayerTest, WithoutWeightsItStaysConnectedForASlowReceiver) {
  WriteLog(Path("a.tfrecord"), 20);
  ReplayConfig config = Config({Path("a.tfrecord")});
  config.endpoint = "ipc://" + Path("slow");
  config.loop = false;
  config.hold_after_send = milliseconds(3000);
  std::vector<std::string> logs;
  for (int i = 0; i < 20; ++i) logs.push_back(Path("a.tfrecord"));
  config.logs = logs;  // 400 trajectories
  transport::SocketOptions slow_options;
  slow_options.receive_high_water_mark = 2;
  slow_options.receive_timeout = milliseconds(500);
  zmq::socket_t pull = transport::MakeSocket(context_, zmq::socket_type::pull, slow_options);
  transport::Bind(pull, config.endpoint);
  Replayer replayer(context_, config);
  const std::atomic<bool> stop{false};
  ReplaySummary summary;
  std::thread run([&] { summary = replayer.Run(stop); });
  transport::ReceiveCounters counters;
  size_t got = 0;
  while (transport::ReceiveFrame(pull, &counters)) {
    ++got;
    std::this_thread::sleep_for(milliseconds(2));  // slower than the sender
  }
  run.join();
  EXPECT_EQ(summary.sent, 400u);
  EXPECT_EQ(got, 400u);
}

TEST_F(ReplayerTest, WithoutAReceiverItGivesUpAtThePeerTimeout) {
  WriteLog(Path("a.tfrecord"), 3);
  ReplayConfig config = Config({Path("a.tfrecord")});
  // Over ipc (as between processes); an inproc connect before the bind counts as a receiver.
  config.endpoint = "ipc://" + Path("nobody-here");
  config.peer_timeout = milliseconds(300);
  Replayer replayer(context_, config);
  const std::atomic<bool> stop{false};
  const ReplaySummary summary = replayer.Run(stop);
  EXPECT_NE(summary.peer_lost.find("nobody took a trajectory at ipc://"), std::string::npos)
      << summary.peer_lost;
  EXPECT_EQ(summary.sent, 0u);
}

TEST_F(ReplayerTest, LogsThatCannotBeReplayedTogetherAreRefusedBeforeAnythingIsSent) {
  WriteLog(Path("a.tfrecord"), 3);
  WriteLog(Path("king.tfrecord"), 3, "king");
  WriteStringToFile(Path("foreign.txt"), "not a trajectory log, not even framed");
  const auto refused = [&](std::vector<std::string> logs, const std::string& needle) {
    try {
      Replayer replayer(context_, Config(std::move(logs)));
      ADD_FAILURE() << "accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused({Path("a.tfrecord"), Path("king.tfrecord")}, "grid-f 7x7 king trajectories");
  refused({Path("a.tfrecord"), Path("missing.tfrecord")}, "missing.tfrecord");
  refused({Path("foreign.txt")}, "foreign.txt");
  refused({}, "no trajectory log");
}

}  // namespace
}  // namespace rilo::replay
