#include "actor/actor_service.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "rilo/messages.pb.h"
#include "transport/envelope.h"

namespace rilo::actor {

ActorService::ActorService(zmq::context_t& context, ActorServiceConfig config, Actor* actor)
    : context_(context),
      config_(std::move(config)),
      actor_(actor),
      dropped_(RoleLogger("actor")),
      in_flight_limit_(static_cast<uint64_t>(std::max(config_.max_episodes_in_flight, 0))) {}

bool ActorService::Apply(const zmq::message_t& frame) {
  Envelope envelope;
  std::string problem = frame.more()
                            ? std::string("a multi-frame message")
                            : transport::ParseEnvelope(frame, Envelope::kPolicyUpdate, &envelope);
  if (problem.empty()) {
    bool known = false;
    for (const Receipt& r : envelope.policy_update().receipts()) {
      if (r.actor_id() == actor_->actor_id() && r.incarnation() == actor_->incarnation()) {
        received_by_learner_ = std::max(received_by_learner_, r.next_sequence());
        known = true;
      }
    }
    // A learner that has not heard from this incarnation (it just started, or restarted and
    // lost its queue) cannot be waited on for receipts: what was in flight is gone.
    if (!known) received_by_learner_ = actor_->next_sequence();
    const uint64_t own = static_cast<uint64_t>(std::max(config_.max_episodes_in_flight, 0));
    const uint32_t share = envelope.policy_update().in_flight_per_actor();
    in_flight_limit_ = share > 0 && own > 0 ? std::min<uint64_t>(own, share) : own;
    counters_.unconfirmed.store(actor_->next_sequence() - received_by_learner_);
    try {
      if (actor_->ApplyUpdate(envelope.policy_update())) {
        ++counters_.updates_applied;
        counters_.policy_version.store(actor_->policy_version());
      } else {
        ++counters_.updates_ignored;
      }
      return true;
    } catch (const InputError& e) {
      problem = std::string("weights it cannot use: ") + e.what();
    }
  }
  ++counters_.updates_malformed;
  dropped_.Warn("dropped a weights message", problem + ", from " + transport::PeerOf(frame));
  return false;
}

void ActorService::TakeNewestWeights(zmq::socket_t& weights, PeerWatch* watch) {
  zmq::message_t frame;
  // CONFLATE keeps only the newest message, so at most one is waiting.
  while (weights.recv(frame, zmq::recv_flags::dontwait)) {
    if (Apply(frame)) watch->Heard();
  }
}

bool ActorService::WaitForFirstWeights(zmq::socket_t& weights, const std::atomic<bool>& stop,
                                       PeerWatch* watch) {
  transport::ReceiveCounters receive;
  while (actor_->policy_version() < 0) {
    if (stop.load()) return false;
    if (std::optional<zmq::message_t> frame = transport::ReceiveFrame(weights, &receive)) {
      Apply(*frame);
    }
    watch->Check();
  }
  watch->Heard();
  return true;
}

bool ActorService::InFlightFull() const {
  return in_flight_limit_ > 0 && actor_->next_sequence() - received_by_learner_ >= in_flight_limit_;
}

void ActorService::WaitForReceipts(zmq::socket_t& weights, const std::atomic<bool>& stop,
                                   PeerWatch* watch) {
  transport::ReceiveCounters receive;
  const auto since = std::chrono::steady_clock::now();
  const uint64_t received_before = received_by_learner_;
  while (InFlightFull() && !stop.load()) {
    if (std::optional<zmq::message_t> frame = transport::ReceiveFrame(weights, &receive)) {
      if (Apply(*frame)) watch->Heard();
    }
    watch->Check();
    // Receipts that stop moving while the learner still publishes: the episodes in flight
    // were lost on the way (a discriminator restarted with them queued). Waiting longer would
    // wait forever.
    if (received_by_learner_ == received_before &&
        std::chrono::steady_clock::now() - since > config_.lost_in_flight_after) {
      RoleLogger("actor")->warn(
          "actor {}: the learner has not received {} episodes sent over {} ms ago; taking them "
          "as lost and acting on",
          actor_->actor_id(), actor_->next_sequence() - received_by_learner_,
          config_.lost_in_flight_after.count());
      received_by_learner_ = actor_->next_sequence();
    }
  }
}

void ActorService::Run(const std::atomic<bool>& stop) {
  zmq::socket_t trajectories =
      transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::sub, config_.sockets);
  weights.set(zmq::sockopt::conflate, 1);
  weights.set(zmq::sockopt::subscribe, "");
  transport::Connect(trajectories, config_.trajectory_endpoint, config_.sockets);
  transport::Connect(weights, config_.weights_endpoint, config_.sockets);

  const std::string who = "actor " + std::to_string(actor_->actor_id());
  PeerWatch weights_watch(RoleLogger("actor"),
                          "the learner's weights at " + config_.weights_endpoint + " (" + who + ")",
                          config_.peer_timeout, config_.waiting_notice);
  if (!WaitForFirstWeights(weights, stop, &weights_watch)) return;

  PeerWatch queue_watch(
      RoleLogger("actor"),
      "room in the trajectory queue to " + config_.trajectory_endpoint + " (" + who + ")",
      config_.peer_timeout, config_.waiting_notice);
  std::vector<TrajectoryMessage> finished;
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  std::string bytes;
  while (!stop.load()) {
    TakeNewestWeights(weights, &weights_watch);
    weights_watch.Check();
    if (InFlightFull()) {
      ++counters_.paced;
      WaitForReceipts(weights, stop, &weights_watch);
      continue;
    }
    const uint64_t before = actor_->env_steps();
    actor_->Step(&finished);
    counters_.env_steps += actor_->env_steps() - before;
    for (TrajectoryMessage& m : finished) {
      envelope.mutable_trajectory()->Swap(&m);
      envelope.SerializeToString(&bytes);
      queue_watch.Heard();
      while (!transport::SendFrame(trajectories, bytes)) {
        ++counters_.send_retries;
        if (stop.load()) return;
        queue_watch.Check();
      }
      ++counters_.episodes_sent;
      counters_.unconfirmed.store(actor_->next_sequence() - received_by_learner_);
    }
    finished.clear();
  }
}

}  // namespace rilo::actor
