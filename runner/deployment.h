// Where the roles of one job meet (TrainConfig.deployment): the endpoints, resolved and
// checked, and the peer deadline. The embedded run (rilo train) uses the same struct with
// inproc:// endpoints; the role processes use ipc:// in the run folder by default, or the
// ipc:// and tcp:// endpoints the config names.
//   actors --trajectories--> [discriminator --scored_trajectories-->] learner
//   learner --weights (and v)--> actors
// With scorers (discriminator_scorers), the discriminator only trains D:
//   discriminator --scoring--> scorers --scored_trajectories--> learner
//   discriminator --discriminator_weights--> scorers
// Thread safety: pure functions.
#ifndef RILO_RUNNER_DEPLOYMENT_H_
#define RILO_RUNNER_DEPLOYMENT_H_

#include <chrono>
#include <memory>
#include <string>

#include "rilo/train_config.pb.h"
#include "transport/curve.h"
#include "transport/socket.h"

namespace rilo::runner {

struct RoleEndpoints {
  bool imitation = false;
  std::string trajectories;           // actors connect; the discriminator binds, else the learner
  std::string scored_trajectories;    // the discriminator connects; the learner binds (imitation)
  std::string weights;                // the learner binds; actors connect
  int scorers = 0;                    // scorer roles (0: the discriminator scores)
  std::string scoring;                // the discriminator binds; scorers connect (scorers > 0)
  std::string discriminator_weights;  // the same
  std::chrono::milliseconds peer_timeout{0};  // 0: wait forever
  // Actors: episodes sent and not yet received by the learner before an actor waits
  // (actor_service.h; 0: no bound, as inproc's queue bounds itself). The learner shares the
  // same number among all the actors it hears from (PolicyUpdate.in_flight_per_actor).
  int max_episodes_in_flight = 0;

  // deployment.bind_host: what a binding role puts in place of a tcp:// endpoint's host
  // (empty: the endpoint as it is).
  std::string bind_host;

  // What the learner binds for the episodes it learns from.
  const std::string& learner_trajectories() const {
    return imitation ? scored_trajectories : trajectories;
  }
  // What the role that serves `endpoint` binds: tcp://HOST:PORT becomes tcp://BIND_HOST:PORT
  // when bind_host is set; every other endpoint is bound as it is.
  std::string BindAddress(const std::string& endpoint) const;
};

// The embedded run's endpoints: inproc://, no peer deadline (the roles are threads of one
// process and stop together).
RoleEndpoints InprocEndpoints(bool imitation, int scorers = 0);

// The deployment's endpoints for role processes, with the run folder `out` for the default
// ipc:// sockets (<out>/sockets/NAME). The actors keep at most two batches in flight, all
// together: one fills the learner's next batch while it trains on the one before. Throws
// InputError naming the field for an endpoint that is not ipc://PATH or tcp://HOST:PORT, or an
// ipc path longer than the system allows.
RoleEndpoints ProcessEndpoints(const TrainConfig& config, const std::string& out);

// The roles' socket options: a trajectory queue of half a batch at each end keeps the policy
// lag small (the actors wait when the learner falls behind). Over inproc:// that is the whole
// queue; between processes it holds bytes, not messages, and the actors' receipts bound it
// (RoleEndpoints::max_episodes_in_flight).
transport::SocketOptions RoleSocketOptions(const TrainConfig& config);

// The CURVE keys of `role` ("learner", "discriminator", "scorer", "actor" or "replay") under
// the deployment's curve_keys folder, or null when it is empty: servers (learner,
// discriminator) get server.key, clients (discriminator, scorer, actor, replay)
// clients/ROLE.key and server.pub. Throws InputError naming a key file that is missing or
// malformed.
std::shared_ptr<const transport::CurveSecurity> RoleSecurity(const TrainConfig& config,
                                                             const std::string& role);

// Before a role binds `endpoint`: makes the folder of an ipc:// path (nothing for others).
// Throws IoError.
void PrepareToBind(const std::string& endpoint);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_DEPLOYMENT_H_
