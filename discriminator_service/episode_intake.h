// What the discriminator and the scorers share at their sockets: taking one episode frame in
// (parsed, checked against D's map, counted and logged with its source when it cannot be
// used) and handing a frame on to a queue that may be full (waiting for room, with the peer
// watched). Thread safety: the calling service's thread.
#ifndef RILO_DISCRIMINATOR_SERVICE_EPISODE_INTAKE_H_
#define RILO_DISCRIMINATOR_SERVICE_EPISODE_INTAKE_H_

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <zmq.hpp>

#include "common/error.h"
#include "common/logging.h"
#include "common/peer_watch.h"
#include "discriminator_service/discriminator.h"
#include "rilo/messages.pb.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::discriminator {

// Parses `frame` into `envelope` and checks its trajectory with `d`. On success counts it
// received and returns true; otherwise also counts it malformed (by kind) or rejected, logs
// why (rate-limited) and returns false. `Counters` has received, malformed, faults, rejected.
template <typename Counters>
bool TakeEpisode(const zmq::message_t& frame, const Discriminator& d, Counters* counters,
                 RateLimitedLog* dropped, Envelope* envelope) {
  ++counters->received;
  transport::EnvelopeFault fault;
  if (const std::string problem =
          transport::ParseEnvelope(frame, Envelope::kTrajectory, envelope, &fault);
      !problem.empty()) {
    ++counters->malformed;
    counters->faults.Count(fault);
    dropped->Warn("dropped a malformed message", problem + ", from " + transport::PeerOf(frame));
    return false;
  }
  try {
    d.CheckTrajectory(envelope->trajectory().trajectory());
  } catch (const InputError& e) {
    ++counters->rejected;
    dropped->Warn("rejected a trajectory",
                  transport::DescribeStamp(envelope->trajectory().stamp()) + ", from " +
                      transport::PeerOf(frame) + ": " + e.what());
    return false;
  }
  return true;
}

// Sends `bytes`, waiting for room while the queue is full (the receiver's queue is short on
// purpose: it bounds the policy lag); `watch` gives up (PeerLost) when it stays full too long,
// and `while_waiting` (may be empty) runs after each try that found no room. False only when
// `stop` was set first.
inline bool SendWaiting(zmq::socket_t& socket, std::string_view bytes,
                        const std::atomic<bool>& stop, PeerWatch* watch,
                        const std::function<void()>& while_waiting = {}) {
  watch->Heard();
  while (!transport::SendFrame(socket, bytes)) {
    if (stop.load()) return false;
    watch->Check();
    if (while_waiting) while_waiting();
  }
  return true;
}

// Sends each episode of `batch` on in a trajectory envelope, waiting for room; counts each
// sent as forwarded and, when `stop` cut it short, the rest as unsent. Clears `batch`.
// `Counters` has forwarded and unsent.
template <typename Counters>
void ForwardAll(std::vector<TrajectoryMessage>* batch, zmq::socket_t& socket,
                const std::atomic<bool>& stop, PeerWatch* watch, Counters* counters) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  for (size_t i = 0; i < batch->size(); ++i) {
    *envelope.mutable_trajectory() = std::move((*batch)[i]);
    if (!SendWaiting(socket, envelope.SerializeAsString(), stop, watch)) {
      counters->unsent += batch->size() - i;
      break;
    }
    ++counters->forwarded;
  }
  batch->clear();
}

}  // namespace rilo::discriminator

#endif  // RILO_DISCRIMINATOR_SERVICE_EPISODE_INTAKE_H_
