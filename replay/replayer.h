// Replay of trajectory logs into a running job (`rilo replay`): reads recorded streams
// (TrainConfig.record, RUN/records/) or any trajectory log and pushes each trajectory as a
// TrajectoryMessage to a discriminator's or a learner's trajectory endpoint, as an actor would:
// to pretrain or re-score with a discriminator of another method, or to debug a learner on a
// fixed stream. The replayer is one sender with a stamp of its own (an actor id, a random
// incarnation, sequence numbers 0, 1, ...), so receivers count its gaps like any actor's.
//
// Optionally it follows the learner's weights endpoint: each trajectory is then stamped with
// the newest policy version heard (a recorded version would be stale, or from the future, in
// another run), at most `max_in_flight` trajectories go unconfirmed by the learner's receipts,
// and at the end it waits for the receipts of the last ones, so that "confirmed" counts what
// the learner has taken. Without it, "sent" counts what ZeroMQ accepted, and the receiver's own
// counters say what arrived.
//
// Damaged logs replay their whole records (a tolerant read) and the summary lists what was
// skipped; a log that is not a trajectory log at all is refused before anything is sent.
// Thread safety: Run on one thread.
#ifndef RILO_REPLAY_REPLAYER_H_
#define RILO_REPLAY_REPLAYER_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "rilo/trajectory.pb.h"
#include "transport/curve.h"
#include "transport/socket.h"

namespace rilo::replay {

struct ReplayConfig {
  std::vector<std::string> logs;
  // The receiver's trajectory endpoint (the replayer connects, as actors do).
  std::string endpoint;
  // The learner's weights endpoint, or empty (see the file comment).
  std::string weights_endpoint;
  // Trajectories per second; 0 sends as fast as the receiver takes them.
  double rate = 0;
  // Start again at the first log after the last, until stopped.
  bool loop = false;
  // The sender id of the stamps; choose one no actor of the job has (actors count from 0).
  int actor_id = 1000;
  // With weights: trajectories sent and not yet in the learner's receipts before it waits.
  int max_in_flight = 256;
  // How long a send may wait for room, the first weights, or a receipt, before Run throws
  // PeerLost naming what it waited for (0: forever).
  std::chrono::milliseconds peer_timeout{30000};
  // With weights: how long Run waits at the end for the receipts of the last trajectories.
  std::chrono::milliseconds confirm_timeout{10000};
  // Without weights: how long Run stays connected after the last send. libzmq drops what the
  // receiver has not read yet from a peer that disconnects, and without receipts nothing says
  // when it has read everything; a slow receiver needs the time.
  std::chrono::milliseconds hold_after_send{0};
  // CURVE client keys for a secured job (transport/curve.h); null: plain.
  std::shared_ptr<const transport::CurveSecurity> curve;
  // Called about every `progress_interval` while sending, and once at the end.
  std::chrono::milliseconds progress_interval{2000};
};

// One log's first reading: its name, trajectories read, and what its tolerant read skipped.
struct LogReplay {
  std::string path;
  uint64_t trajectories = 0;
  uint64_t skipped = 0;  // damaged stretches and rejected records
  std::string damage;    // TrajectoryLogReader::Summary() when anything was skipped
};

struct ReplaySummary {
  uint64_t sent = 0;            // trajectories ZeroMQ accepted
  int64_t confirmed = -1;       // in the learner's receipts (-1: no weights endpoint)
  uint64_t passes = 0;          // complete passes over the logs
  int64_t policy_version = -1;  // the newest version heard (-1: none, or no weights endpoint)
  bool stopped = false;         // `stop` ended it before the logs did
  std::string peer_lost;        // what it waited for past the peer timeout, if that ended it
  std::vector<LogReplay> logs;  // one per log read so far, from the first pass
  double seconds = 0;
  uint64_t skipped() const;  // over `logs`
};

class Replayer {
 public:
  using Progress = std::function<void(const ReplaySummary&)>;

  // Reads every log's header at once: throws InputError naming a file that is missing, is no
  // trajectory log, or holds another env, move style or map size than the first.
  Replayer(zmq::context_t& context, ReplayConfig config);

  // Sends until the logs end (after one pass, or never with `loop`), `stop` is set, or the
  // receiver (or the learner's weights or receipts) stays away past the peer timeout: then
  // `peer_lost` says what it waited for. Throws zmq::error_t for socket errors.
  ReplaySummary Run(const std::atomic<bool>& stop, const Progress& progress = {});

  const LogHeader& header() const { return header_; }

 private:
  // Run's work; throws PeerLost for Run to note in the summary.
  void Send(const std::atomic<bool>& stop, const Progress& progress, ReplaySummary* summary);

  zmq::context_t& context_;
  ReplayConfig config_;
  LogHeader header_;
};

}  // namespace rilo::replay

#endif  // RILO_REPLAY_REPLAYER_H_
