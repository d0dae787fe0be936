// The actors of a training run: `count` Actors with ids first_id.., each stepping its own
// environments on a thread of its own as an ActorService that pushes episodes to one
// trajectory endpoint (the learner's, or the discriminator's when the run imitates) and takes
// weights from the learner's. Their seeds derive from (seed, the learner's version), so a
// resumed run's actors draw new episodes, not a replay of the first run's.
// Thread safety: construct, Start, Stop and Join on one thread; the destructor stops and
// joins. The in-process pipeline tests drive the same class.
#ifndef RILO_RUNNER_ACTOR_FLEET_H_
#define RILO_RUNNER_ACTOR_FLEET_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "rilo/train_config.pb.h"
#include "runner/deployment.h"
#include "runner/role_threads.h"
#include "transport/socket.h"

namespace rilo::runner {

class ActorFleet {
 public:
  // Builds the actors (no sockets yet). Their seeds derive from (config.seed, seed_salt): the
  // learner's version in the embedded run, a fresh draw per incarnation in an actor process.
  ActorFleet(const TrainConfig& config, uint64_t seed_salt, int first_id, int count);
  ~ActorFleet();  // sets the stop flag given to Start and joins
  ActorFleet(const ActorFleet&) = delete;
  ActorFleet& operator=(const ActorFleet&) = delete;

  // Starts one thread per actor, connected to endpoints.trajectories and endpoints.weights.
  // They act until `stop` is set; an actor that fails logs why, sets `stop` for the others
  // and runs `on_failure` (to stop the rest of the run); Join rethrows the first failure.
  void Start(zmq::context_t& context, const transport::SocketOptions& sockets,
             const RoleEndpoints& endpoints, std::atomic<bool>& stop,
             std::function<void()> on_failure);
  // Sets the stop flag given to Start and joins (what the destructor does; no rethrow).
  void Stop();
  // Waits for every thread; rethrows the first failure. From here on the stop flag given to
  // Start is not touched (it may end before this object).
  void Join();

  const std::vector<std::unique_ptr<actor::Actor>>& actors() const { return actors_; }
  const std::vector<std::unique_ptr<actor::ActorService>>& services() const { return services_; }

 private:
  std::vector<std::unique_ptr<actor::Actor>> actors_;
  std::vector<std::unique_ptr<actor::ActorService>> services_;
  std::atomic<bool>* stop_ = nullptr;
  RoleThreads threads_;  // last: joined before the services go
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_ACTOR_FLEET_H_
