// Test-only: a hostile peer for the fault tests. Connects to a role's trajectory endpoint (a
// PULL) and sends COUNT messages of each kind of bad input, then prints how many of each it
// sent, one "kind count" per line:
//   not_protobuf   random bytes, and valid envelopes cut inside their trajectory
//   other_version  an envelope of protocol version 7
//   wrong_body     an envelope holding a policy_update
//   multipart      a valid trajectory envelope in two frames
//   rejected       well-formed envelopes whose trajectory no role may use: a NaN reward, a map
//                  of the wrong size, positions outside the grid
// With --oversized it also sends one message of 65 MiB, which libzmq refuses by dropping the
// connection (over tcp and ipc) before the role sees it. With --hold S it stays connected S
// seconds after printing its counts: libzmq drops what a receiver has not read yet from a
// peer that disconnects, so a test that compares counts keeps the flood connected meanwhile.
// usage: flood_peer ENDPOINT COUNT [--oversized] [--seed S] [--size N] [--hold S]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>

#include <zmq.hpp>

#include "rilo/messages.pb.h"
#include "transport/socket.h"

namespace {

using rilo::Envelope;

// A well-formed trajectory envelope on a `size` x `size` map of free cells, one step long.
Envelope Trajectory(int size, uint64_t sequence) {
  Envelope e;
  e.set_protocol_version(rilo::PROTOCOL_VERSION_1);
  rilo::TrajectoryMessage* m = e.mutable_trajectory();
  m->mutable_stamp()->set_actor_id(999999);
  m->mutable_stamp()->set_incarnation(0xf100d);
  m->mutable_stamp()->set_sequence(sequence);
  rilo::Trajectory* t = m->mutable_trajectory();
  t->mutable_layout()->set_width(size);
  t->mutable_layout()->set_height(size);
  std::string cells(static_cast<size_t>(size * size), '\0');
  cells.back() = 2;
  t->mutable_layout()->set_cells(cells);
  t->add_positions(size + 1);
  t->add_positions(size + 2);
  t->add_actions(1);
  t->add_rewards(0.0f);
  t->set_outcome(rilo::OUTCOME_TIMEOUT);
  m->add_behaviour_log_probs(-1.0f);
  return e;
}

bool Send(zmq::socket_t& socket, const std::string& bytes, zmq::send_flags flags) {
  for (int tries = 0; tries < 100; ++tries) {
    if (socket.send(zmq::buffer(bytes), flags)) return true;
  }
  return false;  // the role stopped taking messages for 100 send timeouts
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: flood_peer ENDPOINT COUNT [--oversized] [--seed S] [--size N] [--hold S]\n");
    return 2;
  }
  const std::string endpoint = argv[1];
  const int count = std::atoi(argv[2]);
  bool oversized = false;
  uint64_t seed = 1;
  int size = 7;
  int hold_s = 0;
  for (int i = 3; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--oversized") {
      oversized = true;
    } else if (flag == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (flag == "--size" && i + 1 < argc) {
      size = std::atoi(argv[++i]);
    } else if (flag == "--hold" && i + 1 < argc) {
      hold_s = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "flood_peer: unknown argument %s\n", flag.c_str());
      return 2;
    }
  }
  std::mt19937_64 rng(seed);
  zmq::context_t context;
  rilo::transport::SocketOptions options;
  options.send_timeout = std::chrono::milliseconds(100);
  zmq::socket_t push = rilo::transport::MakeSocket(context, zmq::socket_type::push, options);
  // Everything queued at the end still goes out, however slowly the role takes it (run it
  // under a timeout): the test compares the role's counts with what was sent.
  push.set(zmq::sockopt::linger, -1);
  push.connect(endpoint);

  uint64_t sequence = 0;
  int not_protobuf = 0, other_version = 0, wrong_body = 0, multipart = 0, rejected = 0;
  bool ok = true;
  for (int i = 0; i < count && ok; ++i) {
    std::string random(64 + rng() % 4000, '\0');
    for (char& c : random) c = static_cast<char>(rng());
    random[0] = static_cast<char>(0xff);  // never a valid first tag
    ok = ok && Send(push, random, zmq::send_flags::none);
    const std::string whole = Trajectory(size, sequence++).SerializeAsString();
    const size_t cut = 6 + rng() % (whole.size() - 7);  // inside the trajectory field
    ok = ok && Send(push, whole.substr(0, cut), zmq::send_flags::none);
    not_protobuf += 2;

    Envelope version = Trajectory(size, sequence++);
    version.set_protocol_version(static_cast<rilo::ProtocolVersion>(7));
    ok = ok && Send(push, version.SerializeAsString(), zmq::send_flags::none);
    ++other_version;

    Envelope weights;
    weights.set_protocol_version(rilo::PROTOCOL_VERSION_1);
    weights.mutable_policy_update()->set_version(1000000);
    ok = ok && Send(push, weights.SerializeAsString(), zmq::send_flags::none);
    ++wrong_body;

    const std::string frame = Trajectory(size, sequence++).SerializeAsString();
    ok = ok && Send(push, frame, zmq::send_flags::sndmore) &&
         Send(push, frame, zmq::send_flags::none);
    ++multipart;

    Envelope nan = Trajectory(size, sequence++);
    nan.mutable_trajectory()->mutable_trajectory()->set_rewards(0, std::nanf(""));
    Envelope small = Trajectory(size - 2, sequence++);
    Envelope outside = Trajectory(size, sequence++);
    outside.mutable_trajectory()->mutable_trajectory()->set_positions(1, size * size + 5);
    for (const Envelope* e : {&nan, &small, &outside}) {
      ok = ok && Send(push, e->SerializeAsString(), zmq::send_flags::none);
      ++rejected;
    }
  }
  if (oversized && ok) {
    zmq::socket_t big = rilo::transport::MakeSocket(context, zmq::socket_type::push, options);
    big.set(zmq::sockopt::linger, 2000);
    big.connect(endpoint);
    Send(big, std::string(size_t{65} << 20, 'x'), zmq::send_flags::none);
  }
  std::printf("not_protobuf %d\nother_version %d\nwrong_body %d\nmultipart %d\nrejected %d\n",
              not_protobuf, other_version, wrong_body, multipart, rejected);
  std::fflush(stdout);
  if (!ok) std::fprintf(stderr, "flood_peer: the role stopped taking messages\n");
  std::this_thread::sleep_for(std::chrono::seconds(hold_s));
  return ok ? 0 : 1;
}
