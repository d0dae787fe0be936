// The learner as a message-passing component: pulls TrajectoryMessage envelopes, checks each
// one (protocol version, sequence gaps per actor incarnation, content, policy lag), batches
// them into A2C updates, and publishes every new version of the weights with v as a single-
// frame PolicyUpdate envelope. The same code runs over inproc://, ipc:// or tcp://.
// Thread safety: Run is called on one thread, which creates, uses and closes the sockets;
// counters() may be read from any thread.
#ifndef RILO_LEARNER_LEARNER_SERVICE_H_
#define RILO_LEARNER_LEARNER_SERVICE_H_

#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include <zmq.hpp>

#include "learner/learner.h"
#include "transport/socket.h"

namespace rilo::learner {

struct LearnerServiceConfig {
  std::string trajectory_endpoint = "inproc://rilo-trajectories";
  std::string weights_endpoint = "inproc://rilo-weights";
  int batch_episodes = 64;
  // Episodes acted by weights more than this many versions old are dropped (and counted):
  // V-trace corrects small lags, very stale data is not worth learning from.
  int64_t max_policy_lag = 20;
  // Stop once this many env steps were learned from (0: run until stopped).
  uint64_t max_env_steps = 0;
  transport::SocketOptions sockets;
};

struct LearnerServiceCounters {
  std::atomic<uint64_t> received{0};   // envelopes
  std::atomic<uint64_t> malformed{0};  // not an Envelope, other protocol, not a trajectory
  std::atomic<uint64_t> rejected{0};   // a trajectory the learner cannot use
  std::atomic<uint64_t> stale{0};      // beyond max_policy_lag
  std::atomic<uint64_t> lost{0};       // sequence numbers that never arrived
  std::atomic<uint64_t> published{0};  // weight updates sent
  std::atomic<uint64_t> env_steps{0};  // steps learned from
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
  // Returns whether the trajectory should go into the batch; counts why not otherwise.
  bool Admit(const TrajectoryMessage& message);
  void Publish(zmq::socket_t& weights);

  zmq::context_t& context_;
  LearnerServiceConfig config_;
  Learner* learner_;
  UpdateCallback on_update_;
  LearnerServiceCounters counters_;
  std::atomic<bool> stop_requested_{false};
  // Next expected sequence number per (actor id, incarnation).
  std::map<std::pair<int, uint64_t>, uint64_t> next_sequence_;
};

}  // namespace rilo::learner

#endif  // RILO_LEARNER_LEARNER_SERVICE_H_
