#include "runner/actor_fleet.h"

#include <cstdio>
#include <exception>

#include "common/rng.h"
#include "common/thread_name.h"
#include "runner/train_config.h"

namespace rilo::runner {

ActorFleet::ActorFleet(const TrainConfig& config, int64_t policy_version, int first_id, int count) {
  const model::PolicyNetworkConfig network = NetworkConfigOf(config);
  for (int i = first_id; i < first_id + count; ++i) {
    actor::ActorConfig actor_config = ActorConfigOf(config, i);
    actor_config.seed = DeriveSeed(config.seed(), static_cast<uint64_t>(policy_version));
    actors_.push_back(std::make_unique<actor::Actor>(actor_config, network));
  }
}

ActorFleet::~ActorFleet() { Stop(); }

void ActorFleet::Stop() {
  if (stop_ != nullptr) stop_->store(true);
  Join();
}

void ActorFleet::Start(zmq::context_t& context, const transport::SocketOptions& sockets,
                       const std::string& trajectory_endpoint, const std::string& weights_endpoint,
                       std::atomic<bool>& stop, std::function<void()> on_failure) {
  stop_ = &stop;
  actor::ActorServiceConfig service_config;
  service_config.sockets = sockets;
  service_config.trajectory_endpoint = trajectory_endpoint;
  service_config.weights_endpoint = weights_endpoint;
  for (auto& a : actors_) {
    services_.push_back(std::make_unique<actor::ActorService>(context, service_config, a.get()));
  }
  for (size_t i = 0; i < services_.size(); ++i) {
    threads_.emplace_back([this, &stop, on_failure, i] {
      NameThisThread("rilo-actor-" + std::to_string(i));
      try {
        services_[i]->Run(stop);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "rilo: actor failed: %s\n", e.what());
        if (on_failure) on_failure();
      }
    });
  }
}

void ActorFleet::Join() {
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
}

}  // namespace rilo::runner
