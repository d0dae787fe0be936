// The discriminator as a message-passing component between the actors and the learner: pulls
// TrajectoryMessage envelopes from the actors, scores the tau = 1 ones in batches (the
// Discriminator attaches r_imt and takes a D step per batch), and pushes every usable
// trajectory on to the learner with its stamp unchanged, so the learner's sequence and lag
// checks still see the actor. A message that cannot be used is counted and dropped, never
// forwarded half-scored. The same code runs over inproc://, ipc:// or tcp://.
// With a scoring endpoint it only trains D: every usable episode goes on, unscored, to the
// scorers that connect there (round robin, scorer_service.h), D trains on each batch of them,
// and its weights go out on the weights endpoint after every step (and every second, for
// scorers that joined since).
// Thread safety: Run is called on one thread, which creates, uses and closes the sockets;
// counters() may be read from any thread.
#ifndef RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_SERVICE_H_
#define RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_SERVICE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include <zmq.hpp>

#include "common/peer_watch.h"
#include "discriminator_service/discriminator.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::discriminator {

struct DiscriminatorServiceConfig {
  // Bound here: the actors push to it.
  std::string trajectory_endpoint = "inproc://rilo-actor-trajectories";
  // Connected to: the learner's trajectory endpoint.
  std::string learner_endpoint = "inproc://rilo-trajectories";
  // Episodes scored together (one D step, and the batch of dynamic normalization). A partial
  // batch is scored when no episode arrived within the receive timeout.
  int score_batch = 16;
  // With scorers: bound here, the actors' episodes go to the scorers instead of the learner
  // (learner_endpoint unused), and D's weights are published on weights_endpoint (bound).
  // Empty: the service scores itself.
  std::string scoring_endpoint;
  std::string weights_endpoint;
  std::chrono::milliseconds republish_every{1000};
  transport::SocketOptions sockets;
  // While no trajectory arrives, a log line this often says so; after peer_timeout without
  // one, or with the learner's queue full that long, Run throws PeerLost (0: wait forever).
  std::chrono::milliseconds waiting_notice{30000};
  std::chrono::milliseconds peer_timeout{0};
  // Given each usable trajectory as it arrives, before it is scored (may be empty): the place
  // to record the stream (runner/stream_recorder.h). Runs on the service thread.
  std::function<void(const TrajectoryMessage&)> record;
};

struct DiscriminatorServiceCounters {
  std::atomic<uint64_t> received{0};        // envelopes
  std::atomic<uint64_t> malformed{0};       // not an Envelope, other protocol, not a trajectory
  transport::EnvelopeFaultCounters faults;  // `malformed` by kind
  transport::ReceiveCounters receive;       // the trajectory socket's (multipart, oversized)
  std::atomic<uint64_t> rejected{0};        // a trajectory D cannot score (another map size...)
  std::atomic<uint64_t> scored{0};          // tau = 1 episodes scored
  std::atomic<uint64_t> passed{0};          // tau = 0 episodes passed through
  std::atomic<uint64_t> forwarded{0};       // sent to the learner (or to the scorers)
  std::atomic<uint64_t> published{0};       // D's weights sent to the scorers
  std::atomic<uint64_t> unsent{0};          // still unsent when the service stopped
  std::atomic<uint64_t> updates{0};         // D steps
};

class DiscriminatorService {
 public:
  using ScoreCallback = std::function<void(const ScoreMetrics&)>;

  // `discriminator` must outlive the service. `on_score` runs on the service thread after
  // every scored batch (the place to checkpoint D: it is not thread-safe).
  DiscriminatorService(zmq::context_t& context, DiscriminatorServiceConfig config,
                       Discriminator* discriminator, ScoreCallback on_score = {});

  // Binds the actor-facing endpoint (and with scorers the scoring and weights endpoints),
  // connects to the learner, then scores and forwards (or trains and hands on) until `stop`
  // is set. `on_bound` (may be empty) gets the bound actor endpoint before any message.
  void Run(const std::atomic<bool>& stop,
           const std::function<void(const std::string&)>& on_bound = {});

  const DiscriminatorServiceCounters& counters() const { return counters_; }

 private:
  // The actors' episodes, parsed, checked and recorded; one at a time through `take`.
  void Receive(zmq::socket_t& actors, const std::atomic<bool>& stop, PeerWatch* actors_watch,
               const std::function<void(Envelope&)>& take, const std::function<void()>& idle);
  void RunScoring(zmq::socket_t& actors, const std::atomic<bool>& stop, PeerWatch* actors_watch);
  void RunTraining(zmq::socket_t& actors, const std::atomic<bool>& stop, PeerWatch* actors_watch,
                   const std::function<void()>& on_bound);
  void Train(std::vector<TrajectoryMessage>* batch, zmq::socket_t& weights);
  void Publish(zmq::socket_t& weights);
  void ScoreAndForward(std::vector<TrajectoryMessage>* batch, zmq::socket_t& learner,
                       const std::atomic<bool>& stop, PeerWatch* learner_watch);

  zmq::context_t& context_;
  DiscriminatorServiceConfig config_;
  Discriminator* discriminator_;
  ScoreCallback on_score_;
  DiscriminatorServiceCounters counters_;
};

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_DISCRIMINATOR_SERVICE_H_
