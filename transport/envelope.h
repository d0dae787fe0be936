// Reading the one message type every role receives: a single-frame Envelope of the protocol
// version this build speaks, holding the body the receiver expects. What is wrong with a
// frame is said in words, for the receiver's count and its rate-limited log line.
// Thread safety: pure functions.
#ifndef RILO_TRANSPORT_ENVELOPE_H_
#define RILO_TRANSPORT_ENVELOPE_H_

#include <atomic>
#include <cstdint>
#include <string>

#include <zmq.hpp>

#include "rilo/messages.pb.h"

namespace rilo::transport {

// What can be wrong with a received frame, for the receivers' counts by kind.
enum class EnvelopeFault {
  kNone,
  kNotProtobuf,   // not a parsable Envelope (random bytes, a truncated message)
  kOtherVersion,  // another protocol version
  kWrongBody,     // another body than the receiver expects, or none
};

// Parses `frame` into `envelope`. Returns what is wrong with it (not an Envelope, another
// protocol version, another body than `expected`), or an empty string when it is usable;
// `fault` (may be null) gets its kind.
std::string ParseEnvelope(const zmq::message_t& frame, Envelope::BodyCase expected,
                          Envelope* envelope, EnvelopeFault* fault = nullptr);

// Counts of dropped frames by kind, as each receiving role keeps them.
struct EnvelopeFaultCounters {
  std::atomic<uint64_t> not_protobuf{0};
  std::atomic<uint64_t> other_version{0};
  std::atomic<uint64_t> wrong_body{0};
  void Count(EnvelopeFault fault);
};

// "actor 3, incarnation 9f2c..., sequence 17": a trajectory's sender for a log line.
std::string DescribeStamp(const Stamp& stamp);

// Where a received frame came from: "tcp 10.0.0.2" style peer addresses over tcp and ipc
// (libzmq's Peer-Address), "an inproc peer" where libzmq has none.
std::string PeerOf(const zmq::message_t& frame);

}  // namespace rilo::transport

#endif  // RILO_TRANSPORT_ENVELOPE_H_
