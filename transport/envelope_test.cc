#include "transport/envelope.h"

#include <gtest/gtest.h>

#include <string>

#include "transport/socket.h"

namespace rilo::transport {
namespace {

zmq::message_t FrameOf(const std::string& bytes) {
  return zmq::message_t(bytes.data(), bytes.size());
}

TEST(EnvelopeTest, AUsableEnvelopeHasNoProblem) {
  Envelope sent;
  sent.set_protocol_version(PROTOCOL_VERSION_1);
  sent.mutable_trajectory()->mutable_stamp()->set_actor_id(3);
  Envelope got;
  EXPECT_EQ(ParseEnvelope(FrameOf(sent.SerializeAsString()), Envelope::kTrajectory, &got), "");
  EXPECT_EQ(got.trajectory().stamp().actor_id(), 3);
}

TEST(EnvelopeTest, EachProblemIsNamed) {
  Envelope got;
  EXPECT_EQ(ParseEnvelope(FrameOf("\xff\xff\xff"), Envelope::kTrajectory, &got),
            "not a protobuf Envelope (3 bytes)");
  Envelope old;
  old.mutable_trajectory();
  EXPECT_EQ(ParseEnvelope(FrameOf(old.SerializeAsString()), Envelope::kTrajectory, &got),
            "protocol version 0, this build speaks 1");
  Envelope weights;
  weights.set_protocol_version(PROTOCOL_VERSION_1);
  weights.mutable_policy_update();
  EXPECT_EQ(ParseEnvelope(FrameOf(weights.SerializeAsString()), Envelope::kTrajectory, &got),
            "an envelope holding policy_update, expected trajectory");
  Envelope empty;
  empty.set_protocol_version(PROTOCOL_VERSION_1);
  EXPECT_EQ(ParseEnvelope(FrameOf(empty.SerializeAsString()), Envelope::kPolicyUpdate, &got),
            "an envelope holding no body, expected policy_update");
}

TEST(EnvelopeTest, EachProblemHasItsKindAndIsCountedUnderIt) {
  Envelope got;
  EnvelopeFault fault = EnvelopeFault::kWrongBody;
  EnvelopeFaultCounters counts;
  const auto parse = [&](const Envelope& e, Envelope::BodyCase expected) {
    ParseEnvelope(FrameOf(e.SerializeAsString()), expected, &got, &fault);
    counts.Count(fault);
    return fault;
  };
  Envelope good;
  good.set_protocol_version(PROTOCOL_VERSION_1);
  good.mutable_trajectory();
  EXPECT_EQ(parse(good, Envelope::kTrajectory), EnvelopeFault::kNone);
  EXPECT_EQ(parse(good, Envelope::kPolicyUpdate), EnvelopeFault::kWrongBody);
  Envelope old = good;
  old.set_protocol_version(PROTOCOL_VERSION_UNSPECIFIED);
  EXPECT_EQ(parse(old, Envelope::kTrajectory), EnvelopeFault::kOtherVersion);
  ParseEnvelope(FrameOf("\xff\xff\xff"), Envelope::kTrajectory, &got, &fault);
  EXPECT_EQ(fault, EnvelopeFault::kNotProtobuf);
  counts.Count(fault);
  EXPECT_EQ(counts.not_protobuf.load(), 1u);
  EXPECT_EQ(counts.other_version.load(), 1u);
  EXPECT_EQ(counts.wrong_body.load(), 1u);
}

TEST(EnvelopeTest, AStampNamesActorIncarnationAndSequence) {
  Stamp stamp;
  stamp.set_actor_id(3);
  stamp.set_incarnation(0x9f2c);
  stamp.set_sequence(17);
  EXPECT_EQ(DescribeStamp(stamp), "actor 3, incarnation 0000000000009f2c, sequence 17");
}

// The source a receiver names in its log: the peer's address over tcp, none over inproc.
TEST(EnvelopeTest, PeerOfNamesTheTcpPeerAndSaysWhenThereIsNone) {
  zmq::context_t context;
  for (const std::string endpoint : {"tcp://127.0.0.1:*", "inproc://peer-of-test"}) {
    zmq::socket_t pull = MakeSocket(context, zmq::socket_type::pull);
    const std::string bound = Bind(pull, endpoint);
    zmq::socket_t push = MakeSocket(context, zmq::socket_type::push);
    push.connect(bound);
    ASSERT_TRUE(SendFrame(push, "x"));
    ReceiveCounters counters;
    std::optional<zmq::message_t> frame;
    for (int i = 0; i < 50 && !frame; ++i) frame = ReceiveFrame(pull, &counters);
    ASSERT_TRUE(frame.has_value()) << endpoint;
    EXPECT_EQ(PeerOf(*frame), endpoint.rfind("tcp", 0) == 0 ? "peer 127.0.0.1" : "an inproc peer");
  }
}

}  // namespace
}  // namespace rilo::transport
