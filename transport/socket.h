// ZeroMQ sockets as every rilo role uses them: LINGER 0 (closing never blocks), explicit
// high-water marks, a message-size cap and a receive deadline on every receiving socket, and
// single-frame messages only (a multi-frame message is drained, counted and dropped).
// Thread safety: ZeroMQ sockets are not thread-safe; each socket is created, used and closed
// by one thread. The context (one per process) is thread-safe.
#ifndef RILO_TRANSPORT_SOCKET_H_
#define RILO_TRANSPORT_SOCKET_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include <zmq.hpp>

#include "transport/curve.h"

namespace rilo::transport {

struct SocketOptions {
  // Messages queued per peer before a PUSH blocks or a PUB drops.
  int send_high_water_mark = 1000;
  int receive_high_water_mark = 1000;
  // Over tcp and ipc a peer sending a larger message is disconnected by libzmq
  // (ZMQ_MAXMSGSIZE); over inproc ReceiveFrame drops and counts it.
  int64_t max_message_bytes = int64_t{64} << 20;
  // How long a receive waits before it gives up and returns nothing.
  std::chrono::milliseconds receive_timeout{100};
  // How long a send may wait for room in the queue before it reports failure.
  std::chrono::milliseconds send_timeout{1000};
  // CURVE keys (transport/curve.h) for sockets bound or connected with these options through
  // Bind / Connect below; null: plain.
  std::shared_ptr<const CurveSecurity> curve;
};

// What a socket's receiver saw; every message that did not become data is counted here.
// Atomic, so that a role's status thread may read the counts of its service's socket.
struct ReceiveCounters {
  std::atomic<uint64_t> frames{0};     // single-frame messages returned
  std::atomic<uint64_t> multipart{0};  // messages of more than one frame, dropped
  // Larger than max_message_bytes: over inproc dropped here; over tcp and ipc libzmq drops
  // the sender's connection instead and nothing is counted.
  std::atomic<uint64_t> oversized{0};
  std::atomic<uint64_t> timeouts{0};  // receives that ended at the deadline
};

zmq::socket_t MakeSocket(zmq::context_t& context, zmq::socket_type type,
                         const SocketOptions& options = {});

// Binds to `endpoint`; for tcp://host:* returns the endpoint actually bound (with the port).
// Throws IoError naming the endpoint when it cannot be bound.
// With `options.curve` serving, the socket is a CURVE server first.
std::string Bind(zmq::socket_t& socket, const std::string& endpoint,
                 const SocketOptions& options = {});
// Connects to `endpoint`; with `options.curve` connecting, as a CURVE client first.
void Connect(zmq::socket_t& socket, const std::string& endpoint, const SocketOptions& options = {});

// One single-frame message, or nothing when the deadline (the socket's receive timeout)
// passes first. Throws zmq::error_t only for errors other than a timeout or EINTR.
std::optional<zmq::message_t> ReceiveFrame(zmq::socket_t& socket, ReceiveCounters* counters);

// Sends one frame; false when the queue stayed full for the send timeout.
bool SendFrame(zmq::socket_t& socket, std::string_view data);

}  // namespace rilo::transport

#endif  // RILO_TRANSPORT_SOCKET_H_
