// Messaging alone, with null models: episodes through actor -> [discriminator ->] learner as
// the roles send them (single-frame envelopes, the roles' socket options), with every hop
// parsing and the middle one re-serializing, but no network, no scoring and no learning. Over
// ipc:// and tcp:// loopback. items_per_second is episodes; states_per_s counts their env steps,
// to set beside what the real networks consume (BM_EndToEnd's states/s). Three threads at two
// hops: on two cores they share them, as the roles' processes would.
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <thread>

#include <zmq.hpp>

#include "env/grid_world.h"
#include "rilo/messages.pb.h"
#include "runner/deployment.h"
#include "runner/train_config.h"
#include "trajectory_log/trajectory_log.h"
#include "transport/envelope.h"
#include "transport/socket.h"

namespace rilo::bench {
namespace {

// A learner episode of the default config's map (13x13) with `steps` actions.
std::string EpisodeBytes(int steps) {
  env::GridConfig config;
  env::GridWorld world(config, 3);
  world.Reset();
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  TrajectoryMessage* m = envelope.mutable_trajectory();
  m->mutable_stamp()->set_actor_id(1);
  trajlog::BeginGridTrajectory(world.map(), m->mutable_trajectory());
  for (int s = 0; s < steps; ++s) {
    m->mutable_trajectory()->add_positions(world.agent());
    m->mutable_trajectory()->add_actions(s % 4);
    m->mutable_trajectory()->add_rewards(0.0f);
    m->add_behaviour_log_probs(-1.0f);
  }
  return envelope.SerializeAsString();
}

std::string Endpoint(bool tcp, const std::string& name) {
  if (tcp) return "tcp://127.0.0.1:*";
  return "ipc://" + (std::filesystem::temp_directory_path() /
                     ("rilo_bench_" + name + "_" + std::to_string(::getpid())))
                        .string();
}

// Receives, parses, and forwards (middle) or counts (sink) until `stop`.
void Hop(zmq::socket_t& in, zmq::socket_t* out, std::atomic<uint64_t>* count,
         const std::atomic<bool>& stop) {
  transport::ReceiveCounters counters;
  Envelope envelope;
  std::string bytes;
  while (!stop.load()) {
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(in, &counters);
    if (!frame) continue;
    if (!transport::ParseEnvelope(*frame, Envelope::kTrajectory, &envelope).empty()) continue;
    if (out != nullptr) {
      envelope.SerializeToString(&bytes);
      while (!transport::SendFrame(*out, bytes) && !stop.load()) {
      }
    }
    count->fetch_add(1, std::memory_order_relaxed);
  }
}

void BM_Messaging(benchmark::State& state) {
  const bool tcp = state.range(0) == 1;
  const bool middle = state.range(1) == 2;
  constexpr int kSteps = 12;
  transport::SocketOptions options = runner::RoleSocketOptions(runner::DefaultTrainConfig());
  options.receive_timeout = std::chrono::milliseconds(20);
  zmq::context_t context;
  zmq::socket_t sink = transport::MakeSocket(context, zmq::socket_type::pull, options);
  const std::string sink_endpoint = transport::Bind(sink, Endpoint(tcp, "sink"));
  zmq::socket_t middle_in = transport::MakeSocket(context, zmq::socket_type::pull, options);
  zmq::socket_t middle_out = transport::MakeSocket(context, zmq::socket_type::push, options);
  std::string source_endpoint = sink_endpoint;
  if (middle) {
    source_endpoint = transport::Bind(middle_in, Endpoint(tcp, "middle"));
    middle_out.connect(sink_endpoint);
  }
  zmq::socket_t source = transport::MakeSocket(context, zmq::socket_type::push, options);
  source.connect(source_endpoint);

  std::atomic<bool> stop{false};
  std::atomic<uint64_t> sunk{0}, forwarded{0};
  std::thread sink_thread([&] { Hop(sink, nullptr, &sunk, stop); });
  std::thread middle_thread;
  if (middle) middle_thread = std::thread([&] { Hop(middle_in, &middle_out, &forwarded, stop); });

  const std::string bytes = EpisodeBytes(kSteps);
  constexpr uint64_t kBatch = 2000;
  uint64_t sent = 0;
  for (auto _ : state) {
    for (uint64_t i = 0; i < kBatch; ++i) {
      while (!transport::SendFrame(source, bytes)) {
      }
    }
    sent += kBatch;
    while (sunk.load() < sent) std::this_thread::yield();
  }
  stop.store(true);
  sink_thread.join();
  if (middle_thread.joinable()) middle_thread.join();
  state.SetItemsProcessed(static_cast<int64_t>(sent));
  state.SetBytesProcessed(static_cast<int64_t>(sent * bytes.size()));
  state.counters["states_per_s"] =
      benchmark::Counter(static_cast<double>(sent * kSteps), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(tcp ? "tcp" : "ipc") +
                 (middle ? ", actor->D->learner" : ", actor->learner"));
}
BENCHMARK(BM_Messaging)
    ->ArgNames({"tcp", "hops"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rilo::bench
