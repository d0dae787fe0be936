// How long a role has gone without hearing from a peer: while it waits it says so in its log,
// first after `notice` and then at twice the last gap each time, up to a line a minute (a role
// that waits seconds on every update, as an actor beside a slow learner does, logs a few lines,
// not one every `notice`), and after `timeout` it gives up with a PeerLost naming what it
// waited for, so that no role of a distributed job waits forever on a peer that is gone.
// Thread safety: one thread uses a watch.
#ifndef RILO_COMMON_PEER_WATCH_H_
#define RILO_COMMON_PEER_WATCH_H_

#include <chrono>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace rilo {

class PeerWatch {
 public:
  using Clock = std::chrono::steady_clock;

  // `waiting_for` completes "waiting for ...", e.g. "the learner's weights at tcp://h:5002".
  // A zero `timeout` never gives up; a zero `notice` logs nothing.
  PeerWatch(std::shared_ptr<spdlog::logger> logger, std::string waiting_for,
            std::chrono::milliseconds timeout, std::chrono::milliseconds notice);

  // The peer was heard from: the wait starts again.
  void Heard();
  // Logs the notice when one is due; throws PeerLost once the wait exceeds the timeout.
  void Check();
  // How long the current wait has lasted.
  Clock::duration waited() const { return Clock::now() - since_; }

 private:
  std::shared_ptr<spdlog::logger> logger_;
  std::string waiting_for_;
  std::chrono::milliseconds timeout_;
  std::chrono::milliseconds notice_;
  std::chrono::milliseconds gap_;  // until the next notice of this wait
  Clock::time_point since_;
  Clock::time_point next_notice_;
};

}  // namespace rilo

#endif  // RILO_COMMON_PEER_WATCH_H_
