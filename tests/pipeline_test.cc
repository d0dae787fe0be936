// The learner and two actors as message-passing components in one process, over inproc://
// and over tcp://127.0.0.1: weights reach every actor, updates happen, nothing is lost, and
// bad messages are counted without stopping the learner. Waits are on conditions with
// deadlines.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "common/file_util.h"
#include "common/logging.h"
#include "learner/learner.h"
#include "learner/learner_service.h"
#include "runner/actor_fleet.h"
#include "runner/train_config.h"
#include "tests/testing/pacing_trajectory.h"
#include "tests/testing/temp_path.h"
#include "transport/socket.h"

namespace rilo {
namespace {

class PipelineTest : public ::testing::TestWithParam<std::string> {};

// A 7x7 grid-f 4-way world with a tiny network: fast to act and to learn.
TrainConfig SmallConfig() {
  TrainConfig config = runner::DefaultTrainConfig();
  config.set_size(7);
  config.set_reward("dense");
  config.set_channels(4);
  config.set_norm_groups(2);
  config.set_hidden(16);
  config.set_envs_per_actor(8);
  return config;
}

// The role loggers' lines, from a log file this binary adds once (AddLogFile cannot be undone).
std::string LoggedSoFar() {
  static const std::string& path = *new std::string(testing::TempPath("pipeline_test.log"));
  static const bool added = [] {
    std::filesystem::remove(path);
    AddLogFile(path);
    return true;
  }();
  (void)added;
  RoleLogger("learner")->flush();
  return std::filesystem::exists(path) ? ReadFileToString(path) : std::string();
}

TEST_P(PipelineTest, WeightsReachEveryActorAndTrajectoriesReachTheLearner) {
  const bool tcp = GetParam() == "tcp";
  LoggedSoFar();
  const TrainConfig config = SmallConfig();
  const env::EnvConfig grid = runner::EnvConfigOf(config);
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(config);

  zmq::context_t context;
  learner::Learner learner(grid, network, learner::LearnerConfig{}, 1);
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = 16;
  service_config.trajectory_endpoint = tcp ? "tcp://127.0.0.1:*" : "inproc://pipeline-traj";
  service_config.weights_endpoint = tcp ? "tcp://127.0.0.1:*" : "inproc://pipeline-weights";
  std::mutex mu;
  std::condition_variable cv;
  int64_t version = 0;
  learner::LearnerService service(context, service_config, &learner,
                                  [&](const learner::UpdateMetrics& m) {
                                    std::lock_guard<std::mutex> lock(mu);
                                    version = m.version;
                                    cv.notify_all();
                                  });
  std::atomic<bool> stop_learner{false};
  std::promise<std::pair<std::string, std::string>> bound;
  std::thread learner_thread([&] {
    service.Run(stop_learner, [&](const std::string& t, const std::string& w) {
      bound.set_value({t, w});
    });
  });
  auto future = bound.get_future();
  ASSERT_EQ(future.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  const auto [trajectory_endpoint, weights_endpoint] = future.get();

  std::atomic<bool> stop_actors{false};
  runner::ActorFleet fleet(config, 0, 0, 2);
  runner::RoleEndpoints links;
  links.trajectories = trajectory_endpoint;
  links.weights = weights_endpoint;
  fleet.Start(context, transport::SocketOptions{}, links, stop_actors, {});

  // A stranger sends garbage: counted, and learning goes on. (It stays open until the end:
  // with LINGER 0 a socket closed at once may drop what it has not yet sent over tcp.)
  zmq::socket_t stranger = transport::MakeSocket(context, zmq::socket_type::push);
  stranger.connect(trajectory_endpoint);
  ASSERT_TRUE(transport::SendFrame(stranger, "not an envelope"));

  {
    std::unique_lock<std::mutex> lock(mu);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(120), [&] { return version >= 5; }))
        << "learner reached version " << version;
  }
  // Every actor has taken some version newer than the initial one.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  for (const auto& a : fleet.actors()) {
    while (a->policy_version() < 2 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::yield();
    }
    EXPECT_GE(a->policy_version(), 2);
  }
  while (service.counters().malformed.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::yield();
  }
  fleet.Stop();
  stop_learner = true;
  learner_thread.join();

  const learner::LearnerServiceCounters& c = service.counters();
  EXPECT_GE(c.published.load(), 6u);
  EXPECT_EQ(c.malformed.load(), 1u);
  // ... and logged with what is wrong with it and where it came from.
  const std::string logged = LoggedSoFar();
  EXPECT_NE(logged.find(std::string("[learner] [warning] dropped a malformed message: not a "
                                    "protobuf Envelope (15 bytes), from ") +
                        (tcp ? "peer 127.0.0.1" : "an inproc peer")),
            std::string::npos)
      << logged;
  EXPECT_EQ(c.rejected.load(), 0u);
  EXPECT_EQ(c.lost.load(), 0u);
  EXPECT_GT(c.env_steps.load(), 0u);
  for (const auto& s : fleet.services()) {
    EXPECT_GE(s->counters().updates_applied.load(), 1u);
    EXPECT_EQ(s->counters().updates_malformed.load(), 0u);
  }
}

// An actor with a bound on episodes in flight stops sending when the learner's receipts fall
// behind by that many, however fast its episodes are taken off the socket, and goes on once a
// receipt catches up. (Without the bound it would send as fast as it acts.)
// One actor bounded to `in_flight` episodes, fed weights and receipts by hand: `Drain` takes
// its episodes off the socket for a while, publishing the weights every 20 ms with a receipt
// for `receipt` episodes (none before the actor is known) and the learner's share per actor.
class PacingHarness {
 public:
  explicit PacingHarness(int in_flight, const std::string& name)
      : config_(SmallConfig()),
        network_(runner::NetworkConfigOf(config_)),
        learner_(runner::EnvConfigOf(config_), network_, learner::LearnerConfig{}, 1),
        trajectories_(transport::MakeSocket(context_, zmq::socket_type::pull)),
        weights_(transport::MakeSocket(context_, zmq::socket_type::pub)),
        actor_(runner::ActorConfigOf(config_, 5), network_) {
    actor::ActorServiceConfig service_config;
    service_config.trajectory_endpoint = transport::Bind(trajectories_, "inproc://" + name + "-t");
    service_config.weights_endpoint = transport::Bind(weights_, "inproc://" + name + "-w");
    service_config.max_episodes_in_flight = in_flight;
    service_config.lost_in_flight_after = std::chrono::minutes(5);
    service_ = std::make_unique<actor::ActorService>(context_, service_config, &actor_);
    thread_ = std::thread([this] { service_->Run(stop_); });
  }
  ~PacingHarness() {
    stop_ = true;
    thread_.join();
  }

  void Drain(double seconds, uint64_t receipt, uint32_t share = 0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      Envelope envelope;
      envelope.set_protocol_version(PROTOCOL_VERSION_1);
      learner_.MakePolicyUpdate(envelope.mutable_policy_update());
      envelope.mutable_policy_update()->set_in_flight_per_actor(share);
      if (taken_ > 0) {
        Receipt* r = envelope.mutable_policy_update()->add_receipts();
        r->set_actor_id(stamp_.actor_id());
        r->set_incarnation(stamp_.incarnation());
        r->set_next_sequence(receipt);
      }
      transport::SendFrame(weights_, envelope.SerializeAsString());
      zmq::message_t frame;
      while (trajectories_.recv(frame, zmq::recv_flags::dontwait)) {
        Envelope got;
        ASSERT_TRUE(got.ParseFromArray(frame.data(), static_cast<int>(frame.size())));
        stamp_ = got.trajectory().stamp();
        ++taken_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  uint64_t taken() const { return taken_; }
  const actor::ActorServiceCounters& counters() const { return service_->counters(); }

 private:
  TrainConfig config_;
  model::PolicyNetworkConfig network_;
  learner::Learner learner_;
  zmq::context_t context_;
  zmq::socket_t trajectories_;
  zmq::socket_t weights_;
  actor::Actor actor_;
  std::unique_ptr<actor::ActorService> service_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  Stamp stamp_;
  uint64_t taken_ = 0;
};

TEST(ActorPacingTest, AnActorWaitsForTheLearnersReceipts) {
  constexpr int kInFlight = 8;
  PacingHarness h(kInFlight, "pacing");
  h.Drain(1.0, 0);
  ASSERT_GT(h.taken(), 0u) << "the actor sent nothing";
  // From here a receipt for its first episode only: it may send at most kInFlight beyond it,
  // plus the episodes of the step in progress when it noticed (one per environment), beyond
  // what it had sent while the learner did not know it. Unpaced, it sends hundreds a second.
  const uint64_t before = h.counters().episodes_sent.load();
  h.Drain(1.5, 1);
  const uint64_t held = h.counters().episodes_sent.load();
  EXPECT_LE(held, std::max<uint64_t>(before, 1u + kInFlight) + 8u)
      << "sent past the bound while the receipts stood still";
  EXPECT_GT(h.counters().paced.load(), 0u);
  h.Drain(0.5, 1);
  EXPECT_EQ(h.counters().episodes_sent.load(), held) << "sent more without a receipt";
  // Receipts catch up: it acts on.
  h.Drain(1.0, held);
  EXPECT_GT(h.counters().episodes_sent.load(), held);
}

// The learner's share per actor, when smaller than the actor's own bound, is the bound: with
// many actors each keeps only its part of the learner's queue in flight.
TEST(ActorPacingTest, TheLearnersShareBoundsAnActorBelowItsOwnBound) {
  constexpr int kOwn = 40;
  constexpr uint32_t kShare = 2;
  PacingHarness h(kOwn, "share");
  h.Drain(1.0, 0, kShare);
  ASSERT_GT(h.taken(), 0u) << "the actor sent nothing";
  const uint64_t sent = h.counters().episodes_sent.load();
  h.Drain(1.5, sent, kShare);  // a receipt for all it sent, then standing still
  const uint64_t held = h.counters().episodes_sent.load();
  // At most the share beyond the receipt, plus the rest of the step it noticed in (8 envs);
  // its own bound would let it send 40.
  EXPECT_GT(held, sent);
  EXPECT_LE(held, sent + kShare + 8u) << "sent past the learner's share";
}

// A learner service on its own thread over inproc, fed episodes by hand (Send) and read back
// through its weights stream (NextWeights); `name` keeps each test's endpoints apart.
class RunningLearnerService {
 public:
  RunningLearnerService(const std::string& name, learner::LearnerServiceConfig service_config)
      : config_(SmallConfig()),
        learner_(runner::EnvConfigOf(config_), runner::NetworkConfigOf(config_),
                 learner::LearnerConfig{}, 1) {
    service_config.trajectory_endpoint = "inproc://" + name + "-traj";
    service_config.weights_endpoint = "inproc://" + name + "-weights";
    service_ = std::make_unique<learner::LearnerService>(context_, service_config, &learner_);
    std::promise<void> bound;
    std::future<void> bound_future = bound.get_future();
    thread_ = std::thread([this, &bound] {
      service_->Run(stop_, [&](const std::string&, const std::string&) { bound.set_value(); });
    });
    if (bound_future.wait_for(std::chrono::seconds(30)) != std::future_status::ready) {
      ADD_FAILURE() << "the learner service did not bind";
    }
    push_.connect(service_config.trajectory_endpoint);
    sub_.set(zmq::sockopt::subscribe, "");
    sub_.connect(service_config.weights_endpoint);
  }
  ~RunningLearnerService() { Stop(); }

  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  // A valid 6-step episode with this stamp.
  void Send(int actor, uint64_t incarnation, uint64_t sequence) {
    Envelope envelope;
    envelope.set_protocol_version(PROTOCOL_VERSION_1);
    TrajectoryMessage* m = envelope.mutable_trajectory();
    m->mutable_stamp()->set_actor_id(actor);
    m->mutable_stamp()->set_incarnation(incarnation);
    m->mutable_stamp()->set_sequence(sequence);
    *m->mutable_trajectory() = testing::PacingTrajectory(6);
    m->mutable_behaviour_log_probs()->Swap(m->mutable_trajectory()->mutable_behaviour_log_probs());
    ASSERT_TRUE(transport::SendFrame(push_, envelope.SerializeAsString()));
  }

  // Weights messages as they come (re-published every second), until `done` holds for one or
  // `seconds` pass; the last one read.
  PolicyUpdate NextWeights(double seconds, const std::function<bool(const PolicyUpdate&)>& done) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    PolicyUpdate last;
    while (std::chrono::steady_clock::now() < until) {
      transport::ReceiveCounters receive;
      std::optional<zmq::message_t> frame = transport::ReceiveFrame(sub_, &receive);
      Envelope update;
      if (!frame || !update.ParseFromArray(frame->data(), static_cast<int>(frame->size()))) {
        continue;
      }
      last = update.policy_update();
      if (done(last)) break;
    }
    return last;
  }

  const learner::LearnerServiceCounters& counters() const { return service_->counters(); }

 private:
  TrainConfig config_;
  learner::Learner learner_;
  zmq::context_t context_;
  std::unique_ptr<learner::LearnerService> service_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  zmq::socket_t push_ = transport::MakeSocket(context_, zmq::socket_type::push);
  zmq::socket_t sub_ = transport::MakeSocket(context_, zmq::socket_type::sub);
};

// Per (actor, incarnation) sequence numbers: a gap counts the episodes that never came; a
// number taken already is a duplicate, counted and not learned from twice; an incarnation's
// first episode, whatever its number, counts nothing lost (a learner that resumed cannot know
// what its predecessor took).
TEST(LearnerServiceTest, GapsAndDuplicatesAreCountedPerIncarnation) {
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = 64;      // no update: every episode stays in the batch
  service_config.in_flight_episodes = 10;  // shared by the incarnations heard from
  service_config.reorder_wait = std::chrono::milliseconds(0);  // a gap is lost at once
  RunningLearnerService service("sequence", service_config);
  service.Send(1, 11, 0);
  service.Send(1, 11, 1);
  service.Send(1, 11, 1);  // a duplicate
  service.Send(1, 11, 3);  // 2 lost
  service.Send(1, 11, 2);  // too late: taken as a duplicate
  service.Send(2, 22, 7);  // first heard at 7: nothing lost
  service.Send(2, 22, 8);
  service.Send(1, 12, 0);  // actor 1's next incarnation starts afresh
  const learner::LearnerServiceCounters& c = service.counters();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (c.received.load() < 8 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Three incarnations heard from: each may keep ceil(10 / 3) = 4 in flight.
  const PolicyUpdate weights =
      service.NextWeights(30, [](const PolicyUpdate& u) { return u.in_flight_per_actor() == 4; });
  EXPECT_EQ(weights.in_flight_per_actor(), 4u);
  service.Stop();
  EXPECT_EQ(c.received.load(), 8u);
  EXPECT_EQ(c.duplicates.load(), 2u);
  EXPECT_EQ(c.lost.load(), 1u);
  EXPECT_EQ(c.rejected.load(), 0u);
  EXPECT_EQ(c.env_steps.load(), 0u);  // nothing learned yet: 6 episodes wait for a batch of 64
}

// Episodes of one incarnation that overtook each other (through two scorers) are all taken
// while the late one comes within reorder_wait; one missing for longer counts lost, and should
// it still come it is dropped as a duplicate.
TEST(LearnerServiceTest, AnEpisodeOvertakenWithinTheReorderWaitIsTakenNotLost) {
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = 64;
  service_config.reorder_wait = std::chrono::milliseconds(1500);
  RunningLearnerService service("reorder", service_config);
  const learner::LearnerServiceCounters& c = service.counters();
  const auto received = [&c](uint64_t n) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (c.received.load() < n && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return c.received.load();
  };
  service.Send(5, 55, 0);
  service.Send(5, 55, 2);
  service.Send(5, 55, 1);  // overtaken by 2: taken
  service.Send(5, 55, 1);  // now a duplicate
  service.Send(5, 55, 4);  // 3 missing ...
  ASSERT_EQ(received(5), 5u);
  EXPECT_EQ(c.reordered.load(), 1u);
  EXPECT_EQ(c.duplicates.load(), 1u);
  EXPECT_EQ(c.lost.load(), 0u) << "a gap counted lost before the reorder wait ended";
  // ... for longer than the wait (the weights go out every second, and the count with them).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (c.lost.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(c.lost.load(), 1u);
  service.Send(5, 55, 3);  // too late now
  ASSERT_EQ(received(6), 6u);
  service.Stop();
  EXPECT_EQ(c.duplicates.load(), 2u);
  EXPECT_EQ(c.reordered.load(), 1u);
  EXPECT_EQ(c.lost.load(), 1u);
}

// Incarnations that went quiet are forgotten after forget_after: their receipts leave the
// weights messages (which would otherwise grow by one per actor restart, for ever).
TEST(LearnerServiceTest, QuietIncarnationsLeaveTheReceipts) {
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = 64;
  service_config.forget_after = std::chrono::seconds(3);
  RunningLearnerService service("forget", service_config);
  service.Send(3, 33, 0);
  const auto receipts = [](int want) {
    return [want](const PolicyUpdate& u) { return u.receipts_size() == want; };
  };
  EXPECT_EQ(service.NextWeights(2.5, receipts(1)).receipts_size(), 1)
      << "no receipt for the incarnation heard from";
  // Re-published every second; after 3 s of quiet the receipt is gone.
  EXPECT_EQ(service.NextWeights(6, receipts(0)).receipts_size(), 0)
      << "a quiet incarnation still has a receipt";
}

INSTANTIATE_TEST_SUITE_P(Transports, PipelineTest, ::testing::Values("inproc", "tcp"),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace rilo
