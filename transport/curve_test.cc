#include "transport/curve.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "common/error.h"
#include "common/file_util.h"
#include "tests/testing/temp_path.h"
#include "transport/socket.h"

namespace rilo::transport {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

TEST(CurveKeysTest, KeyFilesRoundTripAndAreNeverReplaced) {
  const fs::path dir = testing::TempPath("curve_keys");
  fs::remove_all(dir);
  const CurveKeyPair pair = NewCurveKeyPair();
  WriteKeyPair(dir / "actor", pair);
  const CurveKeyPair read = ReadKeyFile(dir / "actor.key", /*need_secret=*/true);
  EXPECT_EQ(read.public_key, pair.public_key);
  EXPECT_EQ(read.secret_key, pair.secret_key);
  EXPECT_EQ(ReadKeyFile(dir / "actor.pub", false).secret_key, "");
  EXPECT_EQ(fs::status(dir / "actor.key").permissions() & fs::perms::others_read, fs::perms::none);
  EXPECT_THROW(WriteKeyPair(dir / "actor", NewCurveKeyPair()), InputError);
  const auto refused = [&](const std::string& text, bool need_secret, const std::string& needle) {
    WriteStringToFile((dir / "bad.key").string(), text);
    try {
      ReadKeyFile(dir / "bad.key", need_secret);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("public " + pair.public_key + "\n", true, "holds no secret key");
  refused("public tooshort\n", false, "not a 40-character Z85 key");
  refused("", false, "holds no public key");
  refused("private " + pair.secret_key + "\n", false, "unknown line");
  EXPECT_THROW(ReadKeyFile(dir / "missing.key", false), InputError);
  fs::remove_all(dir);
}

// Socket options of a CURVE server with `server`'s pair.
SocketOptions ServerOptions(const CurveKeyPair& server) {
  auto security = std::make_shared<CurveSecurity>();
  security->server = server;
  SocketOptions options;
  options.curve = security;
  return options;
}

// Socket options of a client with `keys` that trusts `server_public_key`; plain when null.
SocketOptions ClientOptions(const CurveKeyPair* keys, const std::string& server_public_key) {
  SocketOptions options;
  if (keys == nullptr) return options;
  auto security = std::make_shared<CurveSecurity>();
  security->client = *keys;
  security->server_public_key = server_public_key;
  options.curve = security;
  return options;
}

// A secured PULL on tcp loopback with one allowed client: that client's messages arrive, an
// unknown key's and a plain client's never do, and each refusal is counted.
TEST(CurveTest, OnlyAnAllowedClientGetsIn) {
  zmq::context_t context;
  const CurveKeyPair server = NewCurveKeyPair();
  const CurveKeyPair allowed = NewCurveKeyPair();
  const CurveKeyPair unknown = NewCurveKeyPair();
  ZapAuthenticator zap(context, {allowed.public_key});
  SocketOptions server_options = ServerOptions(server);
  server_options.receive_timeout = milliseconds(1500);
  zmq::socket_t pull = MakeSocket(context, zmq::socket_type::pull, server_options);
  const std::string endpoint = Bind(pull, "tcp://127.0.0.1:*", server_options);

  const auto client = [&](const CurveKeyPair* keys) {
    const SocketOptions options = ClientOptions(keys, server.public_key);
    zmq::socket_t push = MakeSocket(context, zmq::socket_type::push, options);
    Connect(push, endpoint, options);
    return push;
  };
  ReceiveCounters counters;
  zmq::socket_t stranger = client(&unknown);
  zmq::socket_t plain = client(nullptr);
  // Sends to a connection that never completes only queue: nothing reaches the server.
  SendFrame(stranger, "from an unknown key");
  SendFrame(plain, "from a plain client");
  zmq::socket_t friendly = client(&allowed);
  ASSERT_TRUE(SendFrame(friendly, "from the allowed key"));
  std::optional<zmq::message_t> got = ReceiveFrame(pull, &counters);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->to_string(), "from the allowed key");
  EXPECT_FALSE(ReceiveFrame(pull, &counters).has_value());  // nothing else, within 1.5 s
  EXPECT_GE(zap.admitted(), 1u);
  EXPECT_GE(zap.refused(), 1u);  // the unknown key (the plain client fails its handshake)
}

// Nothing out either: a secured PUB reaches the allowed subscriber, never an unknown one.
TEST(CurveTest, AnUnknownSubscriberHearsNothing) {
  zmq::context_t context;
  const CurveKeyPair server = NewCurveKeyPair();
  const CurveKeyPair allowed = NewCurveKeyPair();
  const CurveKeyPair unknown = NewCurveKeyPair();
  ZapAuthenticator zap(context, {allowed.public_key});
  const SocketOptions server_options = ServerOptions(server);
  zmq::socket_t pub = MakeSocket(context, zmq::socket_type::pub, server_options);
  const std::string endpoint = Bind(pub, "tcp://127.0.0.1:*", server_options);
  const auto subscriber = [&](const CurveKeyPair& keys) {
    SocketOptions options = ClientOptions(&keys, server.public_key);
    options.receive_timeout = milliseconds(50);
    zmq::socket_t sub = MakeSocket(context, zmq::socket_type::sub, options);
    sub.set(zmq::sockopt::subscribe, "");
    Connect(sub, endpoint, options);
    return sub;
  };
  zmq::socket_t friendly = subscriber(allowed);
  zmq::socket_t stranger = subscriber(unknown);
  ReceiveCounters counters;
  int heard = 0, overheard = 0;
  for (int i = 0; i < 40; ++i) {  // two seconds of publishing
    SendFrame(pub, "weights");
    if (ReceiveFrame(friendly, &counters)) ++heard;
    if (ReceiveFrame(stranger, &counters)) ++overheard;
  }
  EXPECT_GT(heard, 0);
  EXPECT_EQ(overheard, 0);
  EXPECT_GE(zap.refused(), 1u);
}

TEST(CurveTest, AnEmptyAllowlistIsRefusedAtTheStart) {
  const fs::path dir = testing::TempPath("curve_allowed");
  fs::remove_all(dir);
  fs::create_directories(dir / "allowed");
  KeyFolder folder{dir};
  EXPECT_THROW(folder.AllowedKeys(), InputError);
  WriteKeyPair(dir / "allowed" / "actor", NewCurveKeyPair());
  EXPECT_EQ(folder.AllowedKeys().size(), 1u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rilo::transport
