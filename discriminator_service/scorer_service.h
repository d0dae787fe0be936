// A scorer: scores the actors' episodes with a copy of D that the discriminator broadcasts,
// so that scoring scales with processes while one discriminator trains D
// (discriminator_service.h with a scoring endpoint). It pulls episodes from the
// discriminator's scoring endpoint, scores them a batch at a time with the newest weights it
// has that is not past the episode's discriminator_version (D before the step that trains on
// it, as Algorithm 1 has it: it keeps the copy before the newest for that), and pushes each on
// to the learner with its stamp unchanged, so the learner's sequence and lag checks still see the
// actor. Like an actor it keeps nothing: a restarted scorer takes the weights again. It scores
// nothing before its first weights; the discriminator's weights (sent at least every second) are
// how it knows the discriminator is alive. Bad input at either socket is counted and dropped.
// Thread safety: Run on one thread, which creates, uses and closes the sockets; counters()
// from any thread.
#ifndef RILO_DISCRIMINATOR_SERVICE_SCORER_SERVICE_H_
#define RILO_DISCRIMINATOR_SERVICE_SCORER_SERVICE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "common/peer_watch.h"
#include "discriminator_service/discriminator.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::discriminator {

struct ScorerServiceConfig {
  std::string episodes_endpoint;  // connected: the discriminator's scoring endpoint
  std::string weights_endpoint;   // connected: where the discriminator publishes D
  std::string learner_endpoint;   // connected: the learner's scored-trajectory endpoint
  // The most episodes scored together (the batch of dynamic normalization): what has arrived,
  // up to this many, is scored as soon as no more is waiting.
  int score_batch = 16;
  int scorer_id = 0;  // for the logs
  transport::SocketOptions sockets;
  // Waiting for D's weights or for room in the learner's queue: a log line this often, and
  // PeerLost after peer_timeout (0: wait forever).
  std::chrono::milliseconds waiting_notice{30000};
  std::chrono::milliseconds peer_timeout{0};
};

struct ScorerServiceCounters {
  std::atomic<uint64_t> received{0};  // episode envelopes
  std::atomic<uint64_t> malformed{0};
  transport::EnvelopeFaultCounters faults;
  transport::ReceiveCounters receive;
  std::atomic<uint64_t> rejected{0};  // a trajectory D cannot score
  std::atomic<uint64_t> scored{0};
  std::atomic<uint64_t> passed{0};
  std::atomic<uint64_t> forwarded{0};
  std::atomic<uint64_t> unsent{0};  // still unsent when the scorer stopped
  std::atomic<uint64_t> weights_applied{0};
  std::atomic<uint64_t> weights_ignored{0};    // older than the version held
  std::atomic<uint64_t> weights_malformed{0};  // not an update, or of another shape
  std::atomic<int64_t> d_version{-1};          // the newest weights' update count; -1 before any
  // Scored by a D that had already trained past the episode's version (both copies newer):
  // the scorer fell more than one D step behind.
  std::atomic<uint64_t> scored_late{0};
  // Connected for episodes: from then on the discriminator may hand this scorer its share.
  std::atomic<bool> taking_episodes{false};
};

class ScorerService {
 public:
  // `discriminator` and `previous` (Discriminator::ForScoring; `previous` may be null: then
  // the newest weights score everything) must outlive the service.
  ScorerService(zmq::context_t& context, ScorerServiceConfig config, Discriminator* discriminator,
                Discriminator* previous = nullptr);

  // Connects, waits for D's first weights, then scores and forwards until `stop` is set.
  void Run(const std::atomic<bool>& stop);

  const ScorerServiceCounters& counters() const { return counters_; }

 private:
  // Applies the newest weights waiting; true when any message came.
  bool TakeWeights(zmq::socket_t& weights);
  void ScoreAndForward(std::vector<TrajectoryMessage>* batch, zmq::socket_t& learner,
                       const std::atomic<bool>& stop, PeerWatch* learner_watch);

  // The copy of D to score `m` with: the newest whose version is not past the episode's.
  Discriminator* CopyFor(const TrajectoryMessage& m);

  zmq::context_t& context_;
  ScorerServiceConfig config_;
  Discriminator* discriminator_;  // the newest weights
  Discriminator* previous_;       // the weights before them (null: not kept)
  ScorerServiceCounters counters_;
};

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_SCORER_SERVICE_H_
