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
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "rilo/train_config.pb.h"
#include "transport/socket.h"

namespace rilo::runner {

class ActorFleet {
 public:
  // Builds the actors (no sockets yet); `policy_version` is the learner's at the start.
  ActorFleet(const TrainConfig& config, int64_t policy_version, int first_id, int count);
  ~ActorFleet();  // sets the stop flag given to Start and joins
  ActorFleet(const ActorFleet&) = delete;
  ActorFleet& operator=(const ActorFleet&) = delete;

  // Starts one thread per actor. They act until `stop` is set; an actor that fails reports
  // on stderr and runs `on_failure` (to stop the rest of the run).
  void Start(zmq::context_t& context, const transport::SocketOptions& sockets,
             const std::string& trajectory_endpoint, const std::string& weights_endpoint,
             std::atomic<bool>& stop, std::function<void()> on_failure);
  // Sets the stop flag given to Start and joins (what the destructor does).
  void Stop();
  void Join();

  const std::vector<std::unique_ptr<actor::Actor>>& actors() const { return actors_; }
  const std::vector<std::unique_ptr<actor::ActorService>>& services() const { return services_; }

 private:
  std::vector<std::unique_ptr<actor::Actor>> actors_;
  std::vector<std::unique_ptr<actor::ActorService>> services_;
  std::vector<std::thread> threads_;
  std::atomic<bool>* stop_ = nullptr;
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_ACTOR_FLEET_H_
