#include "transport/envelope.h"

#include <zmq.h>

#include <cstdio>

namespace rilo::transport {
namespace {

std::string BodyName(Envelope::BodyCase body) {
  switch (body) {
    case Envelope::kTrajectory:
      return "trajectory";
    case Envelope::kPolicyUpdate:
      return "policy_update";
    case Envelope::kDiscriminatorUpdate:
      return "discriminator_update";
    case Envelope::BODY_NOT_SET:
      return "no body";
  }
  return "body " + std::to_string(static_cast<int>(body));
}

}  // namespace

std::string ParseEnvelope(const zmq::message_t& frame, Envelope::BodyCase expected,
                          Envelope* envelope, EnvelopeFault* fault) {
  EnvelopeFault ignored;
  if (fault == nullptr) fault = &ignored;
  *fault = EnvelopeFault::kNone;
  if (!envelope->ParseFromArray(frame.data(), static_cast<int>(frame.size()))) {
    *fault = EnvelopeFault::kNotProtobuf;
    return "not a protobuf Envelope (" + std::to_string(frame.size()) + " bytes)";
  }
  if (envelope->protocol_version() != PROTOCOL_VERSION_1) {
    *fault = EnvelopeFault::kOtherVersion;
    return "protocol version " + std::to_string(static_cast<int>(envelope->protocol_version())) +
           ", this build speaks " + std::to_string(static_cast<int>(PROTOCOL_VERSION_1));
  }
  if (envelope->body_case() != expected) {
    *fault = EnvelopeFault::kWrongBody;
    return "an envelope holding " + BodyName(envelope->body_case()) + ", expected " +
           BodyName(expected);
  }
  return {};
}

void EnvelopeFaultCounters::Count(EnvelopeFault fault) {
  switch (fault) {
    case EnvelopeFault::kNotProtobuf:
      ++not_protobuf;
      break;
    case EnvelopeFault::kOtherVersion:
      ++other_version;
      break;
    case EnvelopeFault::kWrongBody:
      ++wrong_body;
      break;
    case EnvelopeFault::kNone:
      break;
  }
}

std::string DescribeStamp(const Stamp& stamp) {
  char incarnation[17];
  std::snprintf(incarnation, sizeof incarnation, "%016llx",
                static_cast<unsigned long long>(stamp.incarnation()));
  return "actor " + std::to_string(stamp.actor_id()) + ", incarnation " + incarnation +
         ", sequence " + std::to_string(stamp.sequence());
}

std::string PeerOf(const zmq::message_t& frame) {
  // libzmq sets Peer-Address on frames from tcp and ipc connections only.
  const char* address = zmq_msg_gets(frame.handle(), "Peer-Address");
  if (address == nullptr || *address == '\0') return "an inproc peer";
  return std::string("peer ") + address;
}

}  // namespace rilo::transport
