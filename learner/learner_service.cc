#include "learner/learner_service.h"

#include <vector>

#include "common/error.h"
#include "rilo/messages.pb.h"

namespace rilo::learner {

LearnerService::LearnerService(zmq::context_t& context, LearnerServiceConfig config,
                               Learner* learner, UpdateCallback on_update)
    : context_(context),
      config_(std::move(config)),
      learner_(learner),
      on_update_(std::move(on_update)) {
  if (config_.batch_episodes < 1) {
    throw InputError("learner service: batch_episodes = " + std::to_string(config_.batch_episodes) +
                     " is invalid; accepted: >= 1");
  }
}

void LearnerService::Publish(zmq::socket_t& weights) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  learner_->MakePolicyUpdate(envelope.mutable_policy_update());
  // PUB never blocks: a subscriber too slow to take it simply gets a later version.
  if (transport::SendFrame(weights, envelope.SerializeAsString())) ++counters_.published;
}

bool LearnerService::Admit(const TrajectoryMessage& m) {
  const auto key = std::make_pair(m.stamp().actor_id(), m.stamp().incarnation());
  auto [it, fresh] = next_sequence_.try_emplace(key, 0);
  // A new incarnation starts at 0; whatever it skipped before its first message is lost.
  if (m.stamp().sequence() > it->second) counters_.lost += m.stamp().sequence() - it->second;
  if (fresh || m.stamp().sequence() >= it->second) it->second = m.stamp().sequence() + 1;
  try {
    learner_->CheckTrajectory(m);
  } catch (const InputError&) {
    ++counters_.rejected;
    return false;
  }
  if (learner_->version() - m.trajectory().policy_version() > config_.max_policy_lag) {
    ++counters_.stale;
    return false;
  }
  return true;
}

void LearnerService::Run(
    const std::atomic<bool>& stop,
    const std::function<void(const std::string&, const std::string&)>& on_bound) {
  zmq::socket_t trajectories =
      transport::MakeSocket(context_, zmq::socket_type::pull, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::pub, config_.sockets);
  const std::string trajectory_endpoint =
      transport::Bind(trajectories, config_.trajectory_endpoint);
  const std::string weights_endpoint = transport::Bind(weights, config_.weights_endpoint);
  if (on_bound) on_bound(trajectory_endpoint, weights_endpoint);
  Publish(weights);

  transport::ReceiveCounters receive;
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.batch_episodes));
  Envelope envelope;
  auto last_publish = std::chrono::steady_clock::now();
  while (!stop.load() && !stop_requested_.load()) {
    if (config_.max_env_steps > 0 && counters_.env_steps.load() >= config_.max_env_steps) break;
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(trajectories, &receive);
    if (!frame) {
      // Nothing arrived: resend the weights now and then, for subscribers that joined late.
      if (std::chrono::steady_clock::now() - last_publish > std::chrono::seconds(1)) {
        Publish(weights);
        last_publish = std::chrono::steady_clock::now();
      }
      continue;
    }
    ++counters_.received;
    if (!envelope.ParseFromArray(frame->data(), static_cast<int>(frame->size())) ||
        envelope.protocol_version() != PROTOCOL_VERSION_1 || !envelope.has_trajectory()) {
      ++counters_.malformed;
      continue;
    }
    if (!Admit(envelope.trajectory())) continue;
    batch.push_back(std::move(*envelope.mutable_trajectory()));
    if (static_cast<int>(batch.size()) < config_.batch_episodes) continue;
    const UpdateMetrics metrics = learner_->Update(batch);
    counters_.env_steps += static_cast<uint64_t>(metrics.states);
    batch.clear();
    Publish(weights);
    last_publish = std::chrono::steady_clock::now();
    if (on_update_) on_update_(metrics);
  }
}

}  // namespace rilo::learner
