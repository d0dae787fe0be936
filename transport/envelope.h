// Reading the one message type every role receives: a single-frame Envelope of the protocol
// version this build speaks, holding the body the receiver expects. What is wrong with a
// frame is said in words, for the receiver's count and its rate-limited log line.
// Thread safety: pure functions.
#ifndef RILO_TRANSPORT_ENVELOPE_H_
#define RILO_TRANSPORT_ENVELOPE_H_

#include <string>

#include <zmq.hpp>

#include "rilo/messages.pb.h"

namespace rilo::transport {

// Parses `frame` into `envelope`. Returns what is wrong with it (not an Envelope, another
// protocol version, another body than `expected`), or an empty string when it is usable.
std::string ParseEnvelope(const zmq::message_t& frame, Envelope::BodyCase expected,
                          Envelope* envelope);

// "actor 3, incarnation 9f2c..., sequence 17": a trajectory's sender for a log line.
std::string DescribeStamp(const Stamp& stamp);

// Where a received frame came from: "tcp 10.0.0.2" style peer addresses over tcp and ipc
// (libzmq's Peer-Address), "an inproc peer" where libzmq has none.
std::string PeerOf(const zmq::message_t& frame);

}  // namespace rilo::transport

#endif  // RILO_TRANSPORT_ENVELOPE_H_
