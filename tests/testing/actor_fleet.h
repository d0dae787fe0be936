// Test-only: N actor services on threads of the test process, for the in-process pipeline
// tests. Every actor pushes its episodes to one endpoint and takes weights from another;
// Stop() (or the destructor) stops and joins them. Thread safety: one test thread drives it.
#ifndef RILO_TESTS_TESTING_ACTOR_FLEET_H_
#define RILO_TESTS_TESTING_ACTOR_FLEET_H_

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "actor/actor.h"
#include "actor/actor_service.h"

namespace rilo::testing {

class ActorFleet {
 public:
  ActorFleet(zmq::context_t& context, const env::GridConfig& grid,
             const model::PolicyNetworkConfig& network, int count,
             const std::string& trajectory_endpoint, const std::string& weights_endpoint,
             bool self_explore = false) {
    for (int i = 0; i < count; ++i) {
      actor::ActorConfig config;
      config.env = grid;
      config.num_envs = 8;
      config.actor_id = i;
      config.self_explore = self_explore;
      actors_.push_back(std::make_unique<actor::Actor>(config, network));
      actor::ActorServiceConfig sc;
      sc.trajectory_endpoint = trajectory_endpoint;
      sc.weights_endpoint = weights_endpoint;
      services_.push_back(std::make_unique<actor::ActorService>(context, sc, actors_.back().get()));
      threads_.emplace_back([this, s = services_.back().get()] { s->Run(stop_); });
    }
  }
  ~ActorFleet() { Stop(); }
  ActorFleet(const ActorFleet&) = delete;
  ActorFleet& operator=(const ActorFleet&) = delete;

  void Stop() {
    stop_ = true;
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
  }

  const std::vector<std::unique_ptr<actor::Actor>>& actors() const { return actors_; }
  const std::vector<std::unique_ptr<actor::ActorService>>& services() const { return services_; }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::unique_ptr<actor::Actor>> actors_;
  std::vector<std::unique_ptr<actor::ActorService>> services_;
  std::vector<std::thread> threads_;
};

}  // namespace rilo::testing

#endif  // RILO_TESTS_TESTING_ACTOR_FLEET_H_
