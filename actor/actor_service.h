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
  // Episodes sent that the learner has not yet said it received (the receipts in its weights
  // messages) before the actor waits (0: no bound). Between processes the queue to the
  // learner holds many more small episodes than its high-water marks say (ZeroMQ's batching
  // and the kernel's buffers count bytes, not messages): without this credit an actor runs
  // far ahead of the learner, which then drops its episodes as stale. When the learner
  // publishes a share of its queue per actor (PolicyUpdate.in_flight_per_actor) and that is
  // smaller, the share holds: many actors then keep no more in flight than one would.
  int max_episodes_in_flight = 0;
  // Receipts that do not move for this long while the actor waits on them: the episodes in
  // flight are taken as lost (logged) and the actor acts on.
  std::chrono::milliseconds lost_in_flight_after{10000};
};

struct ActorServiceCounters {
  std::atomic<uint64_t> episodes_sent{0};
  std::atomic<uint64_t> send_retries{0};  // sends that waited out a full queue
  std::atomic<uint64_t> updates_applied{0};
  std::atomic<uint64_t> updates_ignored{0};  // not newer than the current weights
  std::atomic<uint64_t> updates_malformed{0};
  std::atomic<uint64_t> env_steps{0};
  std::atomic<uint64_t> paced{0};  // waits for the learner's receipts (max_episodes_in_flight)
  std::atomic<int64_t> policy_version{-1};  // of the weights it acts with (-1: none yet)
  // Episodes sent and not yet in the learner's receipts. What is still unconfirmed when an
  // actor process ends may never arrive: libzmq drops what a receiver has not read from a peer
  // that disconnects, so the actor's summary says how many.
  std::atomic<uint64_t> unconfirmed{0};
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
  // Waits until the learner's receipts leave room for another episode, or `stop` is set.
  void WaitForReceipts(zmq::socket_t& weights, const std::atomic<bool>& stop, PeerWatch* watch);
  bool InFlightFull() const;

  zmq::context_t& context_;
  ActorServiceConfig config_;
  Actor* actor_;
  ActorServiceCounters counters_;
  RateLimitedLog dropped_;            // weights messages it could not use
  uint64_t received_by_learner_ = 0;  // this incarnation's episodes, per the newest receipt
  // max_episodes_in_flight, or the learner's smaller share of it (in_flight_per_actor).
  uint64_t in_flight_limit_ = 0;
};

}  // namespace rilo::actor

#endif  // RILO_ACTOR_ACTOR_SERVICE_H_
