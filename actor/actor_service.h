// The actor as a message-passing component: steps its Actor, pushes every finished episode
// as a single-frame TrajectoryMessage envelope, and between steps takes the newest weights
// from a conflating SUB socket (never blocking a step for them). It takes no step before the
// learner's weights have arrived: acting on its own initial weights would, in a resumed run,
// produce episodes far older than the learner's lag bound. A full trajectory queue makes it
// wait and retry, counted, so nothing is dropped on its side. With a peer_timeout it gives
// up (PeerLost) when the weights stop coming or the queue stays full that long.
// Thread safety: Run is called on one thread, which creates, uses and closes the sockets;
// counters() may be read from any thread.
#ifndef RILO_ACTOR_ACTOR_SERVICE_H_
#define RILO_ACTOR_ACTOR_SERVICE_H_

#include <atomic>
#include <chrono>
#include <string>

#include <zmq.hpp>

#include "actor/actor.h"
#include "common/logging.h"
#include "common/peer_watch.h"
#include "transport/socket.h"

namespace rilo::actor {

struct ActorServiceConfig {
  std::string trajectory_endpoint = "inproc://rilo-trajectories";
  std::string weights_endpoint = "inproc://rilo-weights";
  transport::SocketOptions sockets;
  // While no weights arrive, a log line this often says so; after peer_timeout without any
  // (the learner re-publishes every second) Run throws PeerLost (0: wait forever). The same
  // bound holds for a trajectory queue that stays full.
  std::chrono::milliseconds waiting_notice{5000};
  std::chrono::milliseconds peer_timeout{0};
};

struct ActorServiceCounters {
  std::atomic<uint64_t> episodes_sent{0};
  std::atomic<uint64_t> send_retries{0};  // sends that waited out a full queue
  std::atomic<uint64_t> updates_applied{0};
  std::atomic<uint64_t> updates_ignored{0};  // not newer than the current weights
  std::atomic<uint64_t> updates_malformed{0};
  std::atomic<uint64_t> env_steps{0};
};

class ActorService {
 public:
  // `actor` must outlive the service.
  ActorService(zmq::context_t& context, ActorServiceConfig config, Actor* actor);

  // Waits for the learner's weights, then acts until `stop` is set.
  void Run(const std::atomic<bool>& stop);

  const ActorServiceCounters& counters() const { return counters_; }

 private:
  // Applies the newest waiting weights, if any; tells `watch` when a usable message came.
  void TakeNewestWeights(zmq::socket_t& weights, PeerWatch* watch);
  // Whether the frame was a weights message (applied, or not newer than the current ones).
  bool Apply(const zmq::message_t& frame);
  // Returns false when `stop` was set before any weights arrived.
  bool WaitForFirstWeights(zmq::socket_t& weights, const std::atomic<bool>& stop, PeerWatch* watch);

  zmq::context_t& context_;
  ActorServiceConfig config_;
  Actor* actor_;
  ActorServiceCounters counters_;
  RateLimitedLog dropped_;  // weights messages it could not use
};

}  // namespace rilo::actor

#endif  // RILO_ACTOR_ACTOR_SERVICE_H_
