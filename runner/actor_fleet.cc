#include "runner/actor_fleet.h"

#include <cstdio>
#include <string>

#include "common/logging.h"
#include "common/rng.h"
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
  threads_.JoinThreads();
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
    const std::string id = std::to_string(actors_[i]->actor_id());
    threads_.Spawn(
        "rilo-actor-" + id, "actor", "actor " + id, stop,
        [this, &stop, i] { services_[i]->Run(stop); }, on_failure);
  }
}

void ActorFleet::Join() {
  stop_ = nullptr;  // the flag given to Start may end before this object does
  threads_.Join();
}

}  // namespace rilo::runner
