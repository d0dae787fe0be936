#include "runner/actor_fleet.h"

#include <cstdio>
#include <exception>

#include "common/logging.h"
#include "common/rng.h"
#include "common/thread_name.h"
#include "runner/train_config.h"

namespace rilo::runner {

ActorFleet::ActorFleet(const TrainConfig& config, uint64_t seed_salt, int first_id, int count) {
  const model::PolicyNetworkConfig network = NetworkConfigOf(config);
  for (int i = first_id; i < first_id + count; ++i) {
    actor::ActorConfig actor_config = ActorConfigOf(config, i);
    actor_config.seed = DeriveSeed(config.seed(), seed_salt);
    actors_.push_back(std::make_unique<actor::Actor>(actor_config, network));
  }
}

ActorFleet::~ActorFleet() { Stop(); }

void ActorFleet::Stop() {
  if (stop_ != nullptr) stop_->store(true);
  JoinThreads();
}

void ActorFleet::Start(zmq::context_t& context, const transport::SocketOptions& sockets,
                       const RoleEndpoints& endpoints, std::atomic<bool>& stop,
                       std::function<void()> on_failure) {
  stop_ = &stop;
  actor::ActorServiceConfig service_config;
  service_config.sockets = sockets;
  service_config.trajectory_endpoint = endpoints.trajectories;
  service_config.weights_endpoint = endpoints.weights;
  service_config.peer_timeout = endpoints.peer_timeout;
  service_config.max_episodes_in_flight = endpoints.max_episodes_in_flight;
  for (auto& a : actors_) {
    services_.push_back(std::make_unique<actor::ActorService>(context, service_config, a.get()));
  }
  for (size_t i = 0; i < services_.size(); ++i) {
    threads_.emplace_back([this, &stop, on_failure, i] {
      const int id = actors_[i]->actor_id();
      NameThisThread("rilo-actor-" + std::to_string(id));
      try {
        services_[i]->Run(stop);
      } catch (const std::exception& e) {
        RoleLogger("actor")->error("actor {} failed: {}", id, e.what());
        {
          const std::lock_guard<std::mutex> lock(mutex_);
          if (!failure_) failure_ = std::current_exception();
        }
        stop.store(true);
        if (on_failure) on_failure();
      }
    });
  }
}

void ActorFleet::JoinThreads() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

void ActorFleet::Join() {
  JoinThreads();
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
}

}  // namespace rilo::runner
