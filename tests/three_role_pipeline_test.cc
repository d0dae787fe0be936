// Actors -> discriminator service -> learner, in one process over inproc:// and over
// tcp://127.0.0.1, with self-exploration: weights reach every actor, D takes steps, scored
// trajectories (with imitation rewards) reach the learner, tau = 0 episodes pass through, v
// reaches the actors, and a bad message to the discriminator is counted without stopping it.
// Waits are on conditions with deadlines.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "discriminator_service/discriminator.h"
#include "discriminator_service/discriminator_service.h"
#include "expert/demo_recorder.h"
#include "learner/learner.h"
#include "learner/learner_service.h"
#include "runner/actor_fleet.h"
#include "runner/train_config.h"
#include "tests/testing/temp_path.h"
#include "transport/socket.h"

namespace rilo {
namespace {

using Clock = std::chrono::steady_clock;

// Spins (yielding) until `done` or the deadline; returns done().
template <typename Done>
bool WaitUntil(Clock::time_point deadline, Done done) {
  while (!done() && Clock::now() < deadline) std::this_thread::yield();
  return done();
}

class ThreeRolePipelineTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreeRolePipelineTest, ScoredTrajectoriesReachTheLearnerAndVReachesTheActors) {
  const bool tcp = GetParam() == "tcp";
  TrainConfig config = runner::DefaultTrainConfig();
  config.set_size(7);
  config.set_trap_probability(0.0);  // random walks reach the goal now and then: v moves
  config.set_reward("sparse");
  config.set_channels(4);
  config.set_norm_groups(2);
  config.set_hidden(16);
  config.set_envs_per_actor(8);
  config.set_self_explore(true);
  const env::EnvConfig grid = runner::EnvConfigOf(config);
  const model::PolicyNetworkConfig network = runner::NetworkConfigOf(config);

  expert::DemoRecording recording;
  recording.env = *env::GridOf(grid);
  recording.episodes = 50;
  recording.out = testing::TempPath("three-role-demos.tfrecord");
  recording.overwrite = true;
  expert::RecordPlannerDemos(recording);
  discriminator::DiscriminatorConfig disc_config;
  disc_config.method = discriminator::ImitationMethod::kAtd;
  disc_config.channels = 4;
  disc_config.norm_groups = 2;
  disc_config.conv_layers = 2;
  disc_config.hidden = 16;
  discriminator::Discriminator disc(grid, disc_config,
                                    discriminator::LoadExpertDemos(recording.out, grid));
  std::filesystem::remove(recording.out);

  zmq::context_t context;
  learner::LearnerConfig learner_config;
  learner_config.success_rate_step = 0.05;
  learner::Learner learner(grid, network, learner_config, 1);
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = 16;
  service_config.trajectory_endpoint = tcp ? "tcp://127.0.0.1:*" : "inproc://three-role-traj";
  service_config.weights_endpoint = tcp ? "tcp://127.0.0.1:*" : "inproc://three-role-weights";
  std::mutex mu;
  std::condition_variable cv;
  int64_t version = 0;
  int64_t updates_with_imitation = 0;
  double max_tau_rate = 0;
  learner::LearnerService service(context, service_config, &learner,
                                  [&](const learner::UpdateMetrics& m) {
                                    std::lock_guard<std::mutex> lock(mu);
                                    version = m.version;
                                    updates_with_imitation += m.mean_imitation_return != 0.0;
                                    max_tau_rate = std::max(max_tau_rate, m.tau_rate);
                                    cv.notify_all();
                                  });
  std::atomic<bool> stop_learner{false};
  std::promise<std::pair<std::string, std::string>> learner_bound;
  std::thread learner_thread([&] {
    service.Run(stop_learner, [&](const std::string& t, const std::string& w) {
      learner_bound.set_value({t, w});
    });
  });
  auto learner_future = learner_bound.get_future();
  ASSERT_EQ(learner_future.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  const auto [learner_endpoint, weights_endpoint] = learner_future.get();

  discriminator::DiscriminatorServiceConfig disc_service_config;
  disc_service_config.trajectory_endpoint =
      tcp ? "tcp://127.0.0.1:*" : "inproc://three-role-actors";
  disc_service_config.learner_endpoint = learner_endpoint;
  disc_service_config.score_batch = 8;
  discriminator::DiscriminatorService disc_service(context, disc_service_config, &disc);
  std::atomic<bool> stop_disc{false};
  std::promise<std::string> disc_bound;
  std::thread disc_thread(
      [&] { disc_service.Run(stop_disc, [&](const std::string& e) { disc_bound.set_value(e); }); });
  auto disc_future = disc_bound.get_future();
  ASSERT_EQ(disc_future.wait_for(std::chrono::seconds(30)), std::future_status::ready);
  const std::string actor_endpoint = disc_future.get();

  std::atomic<bool> stop_actors{false};
  runner::ActorFleet fleet(config, 0, 0, 2);
  runner::RoleEndpoints links;
  links.trajectories = actor_endpoint;
  links.weights = weights_endpoint;
  fleet.Start(context, transport::SocketOptions{}, links, stop_actors, {});
  zmq::socket_t stranger = transport::MakeSocket(context, zmq::socket_type::push);
  stranger.connect(actor_endpoint);
  ASSERT_TRUE(transport::SendFrame(stranger, "not an envelope"));

  {
    std::unique_lock<std::mutex> lock(mu);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(180), [&] { return version >= 8; }))
        << "learner reached version " << version;
  }
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  for (const auto& a : fleet.actors()) {
    EXPECT_TRUE(WaitUntil(deadline, [&] { return a->policy_version() >= 2; }));
    // v, published with the weights, reaches every actor.
    EXPECT_TRUE(WaitUntil(deadline, [&] { return a->success_rate() > 0.0f; }))
        << "actor v " << a->success_rate() << ", learner v " << learner.success_rate();
  }
  EXPECT_TRUE(WaitUntil(deadline, [&] { return disc_service.counters().malformed.load() > 0; }));
  fleet.Stop();
  stop_disc = true;
  disc_thread.join();
  stop_learner = true;
  learner_thread.join();

  const discriminator::DiscriminatorServiceCounters& d = disc_service.counters();
  EXPECT_EQ(d.malformed.load(), 1u);
  EXPECT_EQ(d.rejected.load(), 0u);
  EXPECT_GT(d.scored.load(), 0u);
  EXPECT_GT(d.updates.load(), 0u);
  EXPECT_EQ(static_cast<int64_t>(d.updates.load()), disc.updates());
  // Everything forwarded arrived and was learned from or is still queued; nothing was lost.
  EXPECT_LE(service.counters().received.load(), d.forwarded.load());
  EXPECT_EQ(service.counters().lost.load(), 0u);
  EXPECT_EQ(service.counters().rejected.load(), 0u);
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_GT(updates_with_imitation, 0) << "no scored trajectory reached the learner";
  EXPECT_GT(max_tau_rate, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Transports, ThreeRolePipelineTest, ::testing::Values("inproc", "tcp"),
                         [](const auto& param) { return param.param; });

}  // namespace
}  // namespace rilo
