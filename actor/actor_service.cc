#include "actor/actor_service.h"

#include <optional>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "rilo/messages.pb.h"
#include "transport/envelope.h"

namespace rilo::actor {

ActorService::ActorService(zmq::context_t& context, ActorServiceConfig config, Actor* actor)
    : context_(context), config_(std::move(config)), actor_(actor), dropped_(RoleLogger("actor")) {}

void ActorService::Apply(const zmq::message_t& frame) {
  Envelope envelope;
  std::string problem = frame.more()
                            ? std::string("a multi-frame message")
                            : transport::ParseEnvelope(frame, Envelope::kPolicyUpdate, &envelope);
  if (problem.empty()) {
    try {
      if (actor_->ApplyUpdate(envelope.policy_update())) {
        ++counters_.updates_applied;
      } else {
        ++counters_.updates_ignored;
      }
      return;
    } catch (const InputError& e) {
      problem = std::string("weights it cannot use: ") + e.what();
    }
  }
  ++counters_.updates_malformed;
  dropped_.Warn("dropped a weights message", problem + ", from " + transport::PeerOf(frame));
}

void ActorService::TakeNewestWeights(zmq::socket_t& weights) {
  zmq::message_t frame;
  // CONFLATE keeps only the newest message, so at most one is waiting.
  while (weights.recv(frame, zmq::recv_flags::dontwait)) Apply(frame);
}

bool ActorService::WaitForFirstWeights(zmq::socket_t& weights, const std::atomic<bool>& stop) {
  const auto start = std::chrono::steady_clock::now();
  auto next_notice = start + config_.waiting_notice;
  transport::ReceiveCounters receive;
  while (actor_->policy_version() < 0) {
    if (stop.load()) return false;
    if (std::optional<zmq::message_t> frame = transport::ReceiveFrame(weights, &receive)) {
      Apply(*frame);
    }
    if (std::chrono::steady_clock::now() >= next_notice) {
      next_notice += config_.waiting_notice;
      RoleLogger("actor")->info(
          "actor {}: still waiting for the learner's weights at {} after {} s", actor_->actor_id(),
          config_.weights_endpoint,
          std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - start)
              .count());
    }
  }
  return true;
}

void ActorService::Run(const std::atomic<bool>& stop) {
  zmq::socket_t trajectories =
      transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::sub, config_.sockets);
  weights.set(zmq::sockopt::conflate, 1);
  weights.set(zmq::sockopt::subscribe, "");
  trajectories.connect(config_.trajectory_endpoint);
  weights.connect(config_.weights_endpoint);

  if (!WaitForFirstWeights(weights, stop)) return;

  std::vector<TrajectoryMessage> finished;
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  std::string bytes;
  while (!stop.load()) {
    TakeNewestWeights(weights);
    const uint64_t before = actor_->env_steps();
    actor_->Step(&finished);
    counters_.env_steps += actor_->env_steps() - before;
    for (TrajectoryMessage& m : finished) {
      envelope.mutable_trajectory()->Swap(&m);
      envelope.SerializeToString(&bytes);
      while (!transport::SendFrame(trajectories, bytes)) {
        ++counters_.send_retries;
        if (stop.load()) return;
      }
      ++counters_.episodes_sent;
    }
    finished.clear();
  }
}

}  // namespace rilo::actor
