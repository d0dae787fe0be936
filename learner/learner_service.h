// The learner as a message-passing component: pulls TrajectoryMessage envelopes, checks each
// one (protocol version, sequence gaps per actor incarnation, content, policy lag), batches
// them into A2C updates, and publishes every new version of the weights with v as a single-
// frame PolicyUpdate envelope. The same code runs over inproc://, ipc:// or tcp://.
// Weights reach every actor without relying on timing: the weights socket is an XPUB that
// sees each subscription, and the learner answers a new subscriber with the current weights
// at once (a PUB drops what it sends before a subscriber joins). It also re-publishes while
// it rejects stale trajectories, so an actor acting on old weights is brought up to date
// instead of feeding the learner traffic it must drop, and it re-publishes every second in
// any case. A learner that has dropped nothing but stale trajectories for a while says so.
// Thread safety: Run is called on one thread, which creates, uses and closes the sockets;
// counters() may be read from any thread.
#ifndef RILO_LEARNER_LEARNER_SERVICE_H_
#define RILO_LEARNER_LEARNER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include <zmq.hpp>

#include "learner/learner.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::learner {

struct LearnerServiceConfig {
  std::string trajectory_endpoint = "inproc://rilo-trajectories";
  std::string weights_endpoint = "inproc://rilo-weights";
  int batch_episodes = 64;
  // Episodes acted by weights more than this many versions old are dropped (and counted):
  // V-trace corrects small lags, very stale data is not worth learning from.
  int64_t max_policy_lag = 20;
  // Episodes in flight from all actors together, shared evenly among the incarnations heard
  // from within `active_window` and published as PolicyUpdate.in_flight_per_actor (0: none
  // published; the actors keep their own bound).
  int in_flight_episodes = 0;
  std::chrono::milliseconds active_window{10000};
  // An incarnation not heard from for this long is forgotten: no receipt for it any more, and
  // should it come back it starts afresh (nothing counted lost). Without it, a job whose
  // actors are restarted for days would grow every weights message by a receipt per restart.
  std::chrono::milliseconds forget_after{std::chrono::minutes(10)};
  // How long an episode may trail a later one of its incarnation and still be taken (it may
  // have come through another scorer) before it counts lost; 0 counts it lost at once.
  std::chrono::milliseconds reorder_wait{5000};
  // While only stale trajectories arrive, the weights are re-published at most this often;
  // after `stale_warning` of nothing but stale traffic the learner logs a warning.
  std::chrono::milliseconds stale_republish_interval{100};
  std::chrono::milliseconds stale_warning{5000};
  // Stop once this many env steps were learned from (0: run until stopped).
  uint64_t max_env_steps = 0;
  // While no trajectory arrives, a log line this often says so; after peer_timeout without
  // one Run throws PeerLost (0: wait forever, as the embedded run does).
  std::chrono::milliseconds waiting_notice{30000};
  std::chrono::milliseconds peer_timeout{0};
  transport::SocketOptions sockets;
  // Given each trajectory admitted to a batch (may be empty): the place to record the stream
  // the learner learns from (runner/stream_recorder.h). Runs on the service thread.
  std::function<void(const TrajectoryMessage&)> record;
};

// The most missing sequence numbers the learner waits for per incarnation (scorers in
// parallel reorder a batch or two of episodes); older ones count lost at once.
inline constexpr size_t kReorderWindow = 256;

struct LearnerServiceCounters {
  std::atomic<uint64_t> received{0};        // envelopes
  std::atomic<uint64_t> malformed{0};       // not an Envelope, other protocol, not a trajectory
  transport::EnvelopeFaultCounters faults;  // `malformed` by kind
  transport::ReceiveCounters receive;       // the trajectory socket's (multipart, oversized)
  std::atomic<uint64_t> rejected{0};        // a trajectory the learner cannot use
  std::atomic<uint64_t> stale{0};           // beyond max_policy_lag
  // Sequence numbers that never arrived: an incarnation's episode still missing reorder_wait
  // after a later one came (or when it falls out of the kReorderWindow newest missing ones).
  std::atomic<uint64_t> lost{0};
  std::atomic<uint64_t> duplicates{0};  // a sequence number taken already: dropped
  // Arrived after a later one of its incarnation, within reorder_wait, and taken (scorers in
  // parallel overtake each other).
  std::atomic<uint64_t> reordered{0};
  std::atomic<uint64_t> published{0};    // weight updates sent
  std::atomic<uint64_t> subscribers{0};  // subscriptions seen (each answered with weights)
  std::atomic<uint64_t> env_steps{0};    // steps learned from
  std::atomic<int64_t> version{0};       // of the weights last published
  std::atomic<double> success_rate{0};   // v, as last published
};

class LearnerService {
 public:
  using UpdateCallback = std::function<void(const UpdateMetrics&)>;

  // `learner` must outlive the service.
  LearnerService(zmq::context_t& context, LearnerServiceConfig config, Learner* learner,
                 UpdateCallback on_update = {});

  // Binds, publishes the current weights, then learns until `stop` is set or the step budget
  // is reached. `on_bound` (may be empty) gets the bound trajectory and weights endpoints
  // (tcp://...:* resolved to a port) before any message is read.
  void Run(const std::atomic<bool>& stop,
           const std::function<void(const std::string&, const std::string&)>& on_bound = {});

  // Makes Run return soon, as if `stop` were set (from any thread).
  void RequestStop() { stop_requested_.store(true); }

  const LearnerServiceCounters& counters() const { return counters_; }

 private:
  enum class Verdict { kAdmit, kReject, kStale, kDuplicate };
  // Whether the trajectory goes into the batch; counts why not otherwise, and for a
  // rejection says why in `why`.
  Verdict Admit(const TrajectoryMessage& message, std::string* why);
  void Publish(zmq::socket_t& weights);
  // Reads the subscriptions waiting on the XPUB socket; true when a subscriber joined.
  bool TakeSubscriptions(zmq::socket_t& weights);

  zmq::context_t& context_;
  LearnerServiceConfig config_;
  Learner* learner_;
  UpdateCallback on_update_;
  LearnerServiceCounters counters_;
  std::atomic<bool> stop_requested_{false};
  // A sequence number below the highest received that has not arrived: since when, and
  // whether it counts lost should it not come (not for those before an incarnation's first
  // episode heard, which a resumed learner cannot judge).
  struct Missing {
    std::chrono::steady_clock::time_point since;
    bool counts = true;
  };
  // What the learner knows of one actor incarnation: the next sequence number past the
  // highest received, when it last heard from it, and what is missing below it.
  struct Incarnation {
    uint64_t next_sequence = 0;
    std::chrono::steady_clock::time_point last_heard;
    std::map<uint64_t, Missing> missing;
  };
  // Counts lost and forgets the missing numbers of `known` waited for longer than
  // reorder_wait (all of them with `all`).
  void ExpireMissing(Incarnation* known, std::chrono::steady_clock::time_point now, bool all);
  std::map<std::pair<int, uint64_t>, Incarnation> incarnations_;  // by (actor id, incarnation)
};

}  // namespace rilo::learner

#endif  // RILO_LEARNER_LEARNER_SERVICE_H_
