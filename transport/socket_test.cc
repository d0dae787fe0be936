#include "transport/socket.h"

#include <gtest/gtest.h>

#include <chrono>
#include <string>

namespace rilo::transport {
namespace {

class SocketTest : public ::testing::TestWithParam<std::string> {
 protected:
  zmq::context_t context_;
};

TEST_P(SocketTest, PushPullDeliversSingleFramesAndDropsMultipartCountingIt) {
  zmq::socket_t pull = MakeSocket(context_, zmq::socket_type::pull);
  const std::string endpoint = Bind(pull, GetParam());
  zmq::socket_t push = MakeSocket(context_, zmq::socket_type::push);
  push.connect(endpoint);

  ASSERT_TRUE(SendFrame(push, "first"));
  push.send(zmq::str_buffer("two"), zmq::send_flags::sndmore);
  push.send(zmq::str_buffer("frames"), zmq::send_flags::none);
  ASSERT_TRUE(SendFrame(push, "second"));

  ReceiveCounters counters;
  std::optional<zmq::message_t> m = ReceiveFrame(pull, &counters);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->to_string(), "first");
  m = ReceiveFrame(pull, &counters);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->to_string(), "second");
  EXPECT_EQ(counters.frames, 2u);
  EXPECT_EQ(counters.multipart, 1u);
}

TEST_P(SocketTest, ReceiveGivesUpAtTheDeadline) {
  SocketOptions options;
  options.receive_timeout = std::chrono::milliseconds(50);
  zmq::socket_t pull = MakeSocket(context_, zmq::socket_type::pull, options);
  Bind(pull, GetParam());
  ReceiveCounters counters;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(ReceiveFrame(pull, &counters).has_value());
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_GE(waited, std::chrono::milliseconds(40));
  EXPECT_LT(waited, std::chrono::seconds(5));  // bounded, not a timing assertion on speed
  EXPECT_EQ(counters.timeouts, 1u);
}

TEST_P(SocketTest, OversizedMessagesNeverArrive) {
  SocketOptions small;
  small.max_message_bytes = 1000;
  small.receive_timeout = std::chrono::milliseconds(200);
  zmq::socket_t pull = MakeSocket(context_, zmq::socket_type::pull, small);
  const std::string endpoint = Bind(pull, GetParam());
  zmq::socket_t push = MakeSocket(context_, zmq::socket_type::push);
  push.connect(endpoint);
  ASSERT_TRUE(SendFrame(push, std::string(5000, 'x')));
  ReceiveCounters counters;
  EXPECT_FALSE(ReceiveFrame(pull, &counters).has_value());
  EXPECT_EQ(counters.frames, 0u);
}

INSTANTIATE_TEST_SUITE_P(Transports, SocketTest,
                         ::testing::Values("inproc://socket-test", "tcp://127.0.0.1:*"),
                         [](const auto& param) { return param.index == 0 ? "inproc" : "tcp"; });

}  // namespace
}  // namespace rilo::transport
