#include "transport/socket.h"

#include <cerrno>

#include "common/error.h"

namespace rilo::transport {

zmq::socket_t MakeSocket(zmq::context_t& context, zmq::socket_type type,
                         const SocketOptions& options) {
  zmq::socket_t socket(context, type);
  socket.set(zmq::sockopt::linger, 0);
  socket.set(zmq::sockopt::sndhwm, options.send_high_water_mark);
  socket.set(zmq::sockopt::rcvhwm, options.receive_high_water_mark);
  socket.set(zmq::sockopt::maxmsgsize, options.max_message_bytes);
  socket.set(zmq::sockopt::rcvtimeo, static_cast<int>(options.receive_timeout.count()));
  socket.set(zmq::sockopt::sndtimeo, static_cast<int>(options.send_timeout.count()));
  return socket;
}

std::string Bind(zmq::socket_t& socket, const std::string& endpoint, const SocketOptions& options) {
  SecureServer(socket, options.curve.get());
  try {
    socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    std::string hint;
    if (e.num() == ENODEV) {
      hint = " (a tcp:// bind takes an interface name, an IP address or *, not a host name)";
    } else if (e.num() == EADDRINUSE) {
      hint = " (another process holds it: a second copy of this job, or another job)";
    }
    throw IoError("cannot bind " + endpoint + ": " + e.what() + hint);
  }
  return socket.get(zmq::sockopt::last_endpoint);
}

void Connect(zmq::socket_t& socket, const std::string& endpoint, const SocketOptions& options) {
  SecureClient(socket, options.curve.get());
  socket.connect(endpoint);
}

std::optional<zmq::message_t> ReceiveFrame(zmq::socket_t& socket, ReceiveCounters* counters) {
  while (true) {
    zmq::message_t message;
    zmq::recv_result_t got;
    try {
      got = socket.recv(message, zmq::recv_flags::none);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;  // a signal: try again within a fresh deadline
      throw;
    }
    if (!got) {
      ++counters->timeouts;
      return std::nullopt;
    }
    if (!message.more()) {
      const int64_t cap = socket.get(zmq::sockopt::maxmsgsize);
      if (cap >= 0 && static_cast<int64_t>(message.size()) > cap) {
        ++counters->oversized;
        continue;
      }
      ++counters->frames;
      return message;
    }
    // Our protocol is one frame per message: drain the rest of this one and drop it. The
    // frames of a message arrive together, so this does not wait.
    ++counters->multipart;
    while (message.more()) {
      if (!socket.recv(message, zmq::recv_flags::dontwait)) break;
    }
  }
}

bool SendFrame(zmq::socket_t& socket, std::string_view data) {
  while (true) {
    try {
      return socket.send(zmq::buffer(data.data(), data.size()), zmq::send_flags::none).has_value();
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
  }
}

}  // namespace rilo::transport
