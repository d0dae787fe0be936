// Scorers between the discriminator and the learner, in one process over inproc://: a scorer
// alone against a hand-driven discriminator (bad weights and bad episodes counted and dropped,
// good ones scored and forwarded with their stamps), and the discriminator in its training
// mode with two scorers (every episode reaches the learner once, scored, and D's steps reach
// the scorers, also those that start after the discriminator is waiting for them). Waits are on
// conditions with deadlines.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "discriminator_service/discriminator.h"
#include "discriminator_service/discriminator_service.h"
#include "discriminator_service/scorer_service.h"
#include "env/grid_config.h"
#include "model/compute_threads.h"
#include "tests/testing/pacing_trajectory.h"
#include "transport/socket.h"

namespace rilo {
namespace {

using Clock = std::chrono::steady_clock;

bool WaitFor(double seconds, const std::function<bool()>& done) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (!done() && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

env::GridConfig PacingGrid() {
  env::GridConfig c;
  c.kind = env::GridKind::kFull;
  c.moves = env::MoveStyle::kFourWay;
  c.size = testing::kPacingMapSize;
  return env::ValidateGridConfig(c);
}

discriminator::DiscriminatorConfig SmallD() {
  discriminator::DiscriminatorConfig c;
  c.method = discriminator::ImitationMethod::kCsd;
  c.channels = 4;
  c.norm_groups = 2;
  c.conv_layers = 2;
  c.hidden = 16;
  return c;
}

// An actor's episode: pacing `length` steps, with this stamp.
std::string Episode(int actor, uint64_t sequence, int length) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  TrajectoryMessage* m = envelope.mutable_trajectory();
  m->mutable_stamp()->set_actor_id(actor);
  m->mutable_stamp()->set_incarnation(77);
  m->mutable_stamp()->set_sequence(sequence);
  *m->mutable_trajectory() = testing::PacingTrajectory(length);
  m->mutable_trajectory()->set_tau(true);
  return envelope.SerializeAsString();
}

std::string Weights(const discriminator::Discriminator& d, int64_t version) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  d.WriteUpdate(envelope.mutable_discriminator_update());
  envelope.mutable_discriminator_update()->set_version(version);
  return envelope.SerializeAsString();
}

// What reaches the learner's end: every trajectory, by sequence number.
std::map<uint64_t, TrajectoryMessage> Drain(zmq::socket_t& learner, size_t want, double seconds) {
  std::map<uint64_t, TrajectoryMessage> got;
  transport::ReceiveCounters counters;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  while (got.size() < want && Clock::now() < deadline) {
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(learner, &counters);
    Envelope envelope;
    if (!frame || !envelope.ParseFromArray(frame->data(), static_cast<int>(frame->size()))) {
      continue;
    }
    const uint64_t sequence = envelope.trajectory().stamp().sequence();
    EXPECT_TRUE(got.emplace(sequence, envelope.trajectory()).second)
        << "sequence " << sequence << " came twice";
  }
  return got;
}

TEST(ScorerServiceTest, BadInputIsCountedAndDroppedAndGoodEpisodesAreScoredAndForwarded) {
  model::UseOneComputeThread();
  const env::GridConfig grid = PacingGrid();
  zmq::context_t context;
  zmq::socket_t episodes = transport::MakeSocket(context, zmq::socket_type::push);
  zmq::socket_t weights = transport::MakeSocket(context, zmq::socket_type::pub);
  zmq::socket_t learner = transport::MakeSocket(context, zmq::socket_type::pull);
  transport::Bind(episodes, "inproc://scorer-alone-episodes");
  transport::Bind(weights, "inproc://scorer-alone-weights");
  transport::Bind(learner, "inproc://scorer-alone-learner");

  std::unique_ptr<discriminator::Discriminator> copy =
      discriminator::Discriminator::ForScoring(grid, SmallD());
  discriminator::ScorerServiceConfig config;
  config.episodes_endpoint = "inproc://scorer-alone-episodes";
  config.weights_endpoint = "inproc://scorer-alone-weights";
  config.learner_endpoint = "inproc://scorer-alone-learner";
  config.score_batch = 4;
  discriminator::ScorerService scorer(context, config, copy.get());
  std::atomic<bool> stop{false};
  std::thread thread([&] { scorer.Run(stop); });
  const discriminator::ScorerServiceCounters& c = scorer.counters();

  // Until the scorer has subscribed, what is published is lost: send each kind until counted.
  discriminator::DiscriminatorConfig wider = SmallD();
  wider.channels = 8;
  const std::string other_shape =
      Weights(*discriminator::Discriminator::ForScoring(grid, wider), 5);
  const auto until_counted = [&](const std::string& bytes, const std::atomic<uint64_t>& counter) {
    return WaitFor(30, [&] {
      transport::SendFrame(weights, bytes);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return counter.load() > 0;
    });
  };
  ASSERT_TRUE(until_counted("not an envelope", c.weights_malformed));
  const uint64_t garbage = c.weights_malformed.load();
  ASSERT_TRUE(WaitFor(30, [&] {
    transport::SendFrame(weights, other_shape);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return c.weights_malformed.load() > garbage;
  }));
  EXPECT_EQ(c.d_version.load(), -1) << "scoring with weights it refused";
  EXPECT_EQ(c.received.load(), 0u) << "took episodes before any weights";
  ASSERT_TRUE(until_counted(Weights(*copy, 3), c.weights_applied));
  EXPECT_EQ(c.d_version.load(), 3);
  ASSERT_TRUE(until_counted(Weights(*copy, 1), c.weights_ignored));  // older: not applied
  EXPECT_EQ(c.d_version.load(), 3);

  // Episodes: four good ones among a non-envelope, policy weights and one off the map.
  Envelope off_map;
  off_map.ParseFromString(Episode(1, 90, 5));
  off_map.mutable_trajectory()->mutable_trajectory()->set_positions(2, 1000);
  Envelope wrong_body;
  wrong_body.set_protocol_version(PROTOCOL_VERSION_1);
  wrong_body.mutable_policy_update()->set_version(1);
  ASSERT_TRUE(transport::SendFrame(episodes, Episode(1, 0, 3)));
  ASSERT_TRUE(transport::SendFrame(episodes, "\x08\x01garbage"));
  ASSERT_TRUE(transport::SendFrame(episodes, Episode(1, 1, 4)));
  ASSERT_TRUE(transport::SendFrame(episodes, off_map.SerializeAsString()));
  ASSERT_TRUE(transport::SendFrame(episodes, wrong_body.SerializeAsString()));
  ASSERT_TRUE(transport::SendFrame(episodes, Episode(1, 2, 5)));
  ASSERT_TRUE(transport::SendFrame(episodes, Episode(1, 3, 6)));
  const std::map<uint64_t, TrajectoryMessage> got = Drain(learner, 4, 30);
  stop = true;
  thread.join();

  ASSERT_EQ(got.size(), 4u);
  for (const auto& [sequence, m] : got) {
    EXPECT_EQ(m.stamp().actor_id(), 1);
    EXPECT_EQ(m.stamp().incarnation(), 77u);
    EXPECT_EQ(m.trajectory().actions_size(), static_cast<int>(sequence) + 3);
    EXPECT_EQ(m.trajectory().imitation_rewards_size(), m.trajectory().actions_size())
        << "sequence " << sequence << " not scored";
  }
  EXPECT_EQ(c.received.load(), 7u);
  EXPECT_EQ(c.malformed.load(), 2u);
  EXPECT_EQ(c.faults.wrong_body.load(), 1u);
  EXPECT_EQ(c.rejected.load(), 1u);
  EXPECT_EQ(c.scored.load(), 4u);
  EXPECT_EQ(c.forwarded.load(), 4u);
}

// The rewards `d` gives one episode.
std::vector<float> RewardsBy(discriminator::Discriminator& d, const std::string& episode) {
  Envelope envelope;
  envelope.ParseFromString(episode);
  std::vector<TrajectoryMessage> one = {envelope.trajectory()};
  d.Score(&one);
  const auto& r = one[0].trajectory().imitation_rewards();
  return {r.begin(), r.end()};
}

// An episode tagged with D's version when it reached the discriminator is scored by D of that
// version (the copy before the newest), not by D after the step that trains on it; one tagged
// older than both copies is scored by the older and counted late.
TEST(ScorerServiceTest, EachEpisodeIsScoredByTheVersionOfDItWasTaggedWith) {
  model::UseOneComputeThread();
  const env::GridConfig grid = PacingGrid();
  // Three versions of D with weights of their own.
  std::vector<std::unique_ptr<discriminator::Discriminator>> versions;
  for (int v = 0; v < 3; ++v)
    versions.push_back(discriminator::Discriminator::ForScoring(grid, SmallD()));
  zmq::context_t context;
  zmq::socket_t episodes = transport::MakeSocket(context, zmq::socket_type::push);
  zmq::socket_t weights = transport::MakeSocket(context, zmq::socket_type::pub);
  zmq::socket_t learner = transport::MakeSocket(context, zmq::socket_type::pull);
  transport::Bind(episodes, "inproc://scorer-versions-episodes");
  transport::Bind(weights, "inproc://scorer-versions-weights");
  transport::Bind(learner, "inproc://scorer-versions-learner");
  std::unique_ptr<discriminator::Discriminator> newest =
      discriminator::Discriminator::ForScoring(grid, SmallD());
  std::unique_ptr<discriminator::Discriminator> previous =
      discriminator::Discriminator::ForScoring(grid, SmallD());
  discriminator::ScorerServiceConfig config;
  config.episodes_endpoint = "inproc://scorer-versions-episodes";
  config.weights_endpoint = "inproc://scorer-versions-weights";
  config.learner_endpoint = "inproc://scorer-versions-learner";
  discriminator::ScorerService scorer(context, config, newest.get(), previous.get());
  std::atomic<bool> stop{false};
  std::thread thread([&] { scorer.Run(stop); });
  const discriminator::ScorerServiceCounters& c = scorer.counters();
  const auto publish = [&](int64_t v) {
    return WaitFor(30, [&] {
      transport::SendFrame(weights, Weights(*versions[static_cast<size_t>(v)], v));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      return c.d_version.load() == v;
    });
  };
  const auto tagged = [](uint64_t sequence, int64_t version) {
    Envelope envelope;
    envelope.ParseFromString(Episode(4, sequence, 6));
    envelope.mutable_trajectory()->set_discriminator_version(version);
    return envelope.SerializeAsString();
  };
  ASSERT_TRUE(publish(0));
  ASSERT_TRUE(publish(1));
  ASSERT_TRUE(transport::SendFrame(episodes, tagged(0, 0)));      // due version 0: the previous
  ASSERT_TRUE(transport::SendFrame(episodes, tagged(1, 1)));      // due version 1: the newest
  ASSERT_TRUE(transport::SendFrame(episodes, Episode(4, 2, 6)));  // untagged: the newest
  std::map<uint64_t, TrajectoryMessage> got = Drain(learner, 3, 30);
  ASSERT_TRUE(publish(2));
  ASSERT_TRUE(transport::SendFrame(episodes, tagged(3, 0)));  // older than both: version 1
  std::map<uint64_t, TrajectoryMessage> late = Drain(learner, 1, 30);
  stop = true;
  thread.join();

  got.merge(late);
  ASSERT_EQ(got.size(), 4u);
  const std::string episode = Episode(4, 0, 6);
  const std::vector<int> due = {0, 1, 1, 1};
  for (const auto& [sequence, m] : got) {
    const std::vector<float> want =
        RewardsBy(*versions[static_cast<size_t>(due[sequence])], episode);
    ASSERT_EQ(m.trajectory().imitation_rewards_size(), static_cast<int>(want.size()));
    for (size_t k = 0; k < want.size(); ++k) {
      EXPECT_NEAR(m.trajectory().imitation_rewards(static_cast<int>(k)), want[k], 1e-6)
          << "sequence " << sequence << " not scored by version " << due[sequence];
    }
  }
  // The versions' rewards differ, so the check above tells them apart.
  EXPECT_GT(std::abs(RewardsBy(*versions[0], episode)[0] - RewardsBy(*versions[1], episode)[0]),
            1e-4);
  EXPECT_EQ(c.scored_late.load(), 1u);
}

TEST(ScorerPipelineTest, TwoScorersScoreEveryEpisodeOnceWhileTheDiscriminatorTrains) {
  model::UseOneComputeThread();
  const env::GridConfig grid = PacingGrid();
  zmq::context_t context;
  zmq::socket_t learner = transport::MakeSocket(context, zmq::socket_type::pull);
  transport::Bind(learner, "inproc://scorers-learner");

  discriminator::DiscriminatorConfig d_config = SmallD();
  d_config.train_episodes = 4;
  discriminator::Discriminator trainer(grid, d_config, {testing::PacingTrajectory(12)});
  discriminator::DiscriminatorServiceConfig disc_config;
  disc_config.trajectory_endpoint = "inproc://scorers-actors";
  disc_config.scoring_endpoint = "inproc://scorers-scoring";
  disc_config.weights_endpoint = "inproc://scorers-d-weights";
  disc_config.learner_endpoint = "inproc://unused";
  disc_config.score_batch = 8;
  discriminator::DiscriminatorService disc(context, disc_config, &trainer);
  std::atomic<bool> stop{false};
  std::atomic<bool> bound{false};
  std::thread disc_thread([&] { disc.Run(stop, [&](const std::string&) { bound = true; }); });
  ASSERT_TRUE(WaitFor(30, [&] { return bound.load(); }));

  // An episode before any scorer: the discriminator waits for one to take it, and must keep
  // sending D's weights meanwhile, since a scorer connects for episodes only once it has them.
  constexpr int kEpisodes = 64;
  zmq::socket_t actor = transport::MakeSocket(context, zmq::socket_type::push);
  actor.connect(disc_config.trajectory_endpoint);
  ASSERT_TRUE(transport::SendFrame(actor, Episode(2, 0, 2)));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));

  std::vector<std::unique_ptr<discriminator::Discriminator>> copies;
  std::vector<std::unique_ptr<discriminator::ScorerService>> scorers;
  std::vector<std::thread> threads;
  for (int i = 0; i < 2; ++i) {
    copies.push_back(discriminator::Discriminator::ForScoring(grid, d_config));
    discriminator::ScorerServiceConfig c;
    c.episodes_endpoint = disc_config.scoring_endpoint;
    c.weights_endpoint = disc_config.weights_endpoint;
    c.learner_endpoint = "inproc://scorers-learner";
    c.score_batch = 8;
    c.scorer_id = i;
    scorers.push_back(
        std::make_unique<discriminator::ScorerService>(context, c, copies.back().get()));
  }
  for (auto& s : scorers) threads.emplace_back([&stop, &s] { s->Run(stop); });
  // Both hold weights (re-published every second) and have connected for episodes. Waiting
  // for the weights alone was not enough: a scorer connects only after applying them, and
  // under load one scorer could take every episode before the other connected.
  ASSERT_TRUE(WaitFor(30, [&] {
    return scorers[0]->counters().taking_episodes.load() &&
           scorers[1]->counters().taking_episodes.load();
  }));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));

  for (int i = 1; i < kEpisodes; ++i) {
    ASSERT_TRUE(transport::SendFrame(actor, Episode(2, static_cast<uint64_t>(i), 2 + i % 7)));
  }
  const std::map<uint64_t, TrajectoryMessage> got = Drain(learner, kEpisodes, 60);
  // D's steps reach the scorers.
  EXPECT_TRUE(WaitFor(30, [&] {
    return scorers[0]->counters().d_version.load() >= 4 &&
           scorers[1]->counters().d_version.load() >= 4;
  }));
  stop = true;
  for (std::thread& t : threads) t.join();
  disc_thread.join();

  ASSERT_EQ(got.size(), static_cast<size_t>(kEpisodes));
  for (const auto& [sequence, m] : got) {
    EXPECT_EQ(m.trajectory().actions_size(), 2 + static_cast<int>(sequence) % 7);
    EXPECT_EQ(m.trajectory().imitation_rewards_size(), m.trajectory().actions_size())
        << "sequence " << sequence << " not scored";
  }
  const discriminator::DiscriminatorServiceCounters& d = disc.counters();
  EXPECT_EQ(d.forwarded.load(), static_cast<uint64_t>(kEpisodes));
  EXPECT_EQ(d.scored.load(), 0u) << "the training discriminator scored";
  // A step per 8 episodes, and one on the partial batch of the first episode alone.
  EXPECT_EQ(d.updates.load(), static_cast<uint64_t>(kEpisodes / 8 + 1));
  EXPECT_EQ(trainer.updates(), kEpisodes / 8 + 1);
  EXPECT_GT(d.published.load(), d.updates.load());  // after each step, and the first
  uint64_t scored = 0;
  for (const auto& s : scorers) {
    EXPECT_GT(s->counters().scored.load(), 0u) << "a scorer got no work";
    EXPECT_EQ(s->counters().malformed.load() + s->counters().weights_malformed.load(), 0u);
    scored += s->counters().scored.load();
  }
  EXPECT_EQ(scored, static_cast<uint64_t>(kEpisodes));
}

}  // namespace
}  // namespace rilo
