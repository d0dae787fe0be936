#include "learner/learner_service.h"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "common/peer_watch.h"
#include "rilo/messages.pb.h"
#include "transport/envelope.h"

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

void LearnerService::ExpireMissing(Incarnation* known, std::chrono::steady_clock::time_point now,
                                   bool all) {
  for (auto it = known->missing.begin(); it != known->missing.end();) {
    if (!all && now - it->second.since <= config_.reorder_wait) {
      ++it;
      continue;
    }
    counters_.lost += it->second.counts;
    it = known->missing.erase(it);
  }
}

void LearnerService::Publish(zmq::socket_t& weights) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  learner_->MakePolicyUpdate(envelope.mutable_policy_update());
  // One pass: forget the incarnations quiet too long, write a receipt for the others, and
  // count those heard from lately for the share of the in-flight bound.
  const auto now = std::chrono::steady_clock::now();
  int active = 0;
  for (auto it = incarnations_.begin(); it != incarnations_.end();) {
    const bool forget = now - it->second.last_heard > config_.forget_after;
    ExpireMissing(&it->second, now, forget);
    if (forget) {
      it = incarnations_.erase(it);
      continue;
    }
    active += it->second.last_heard >= now - config_.active_window;
    Receipt* r = envelope.mutable_policy_update()->add_receipts();
    r->set_actor_id(it->first.first);
    r->set_incarnation(it->first.second);
    r->set_next_sequence(it->second.next_sequence);
    ++it;
  }
  if (config_.in_flight_episodes > 0) {
    const int sharers = std::max(active, 1);
    const int share = (config_.in_flight_episodes + sharers - 1) / sharers;
    envelope.mutable_policy_update()->set_in_flight_per_actor(
        static_cast<uint32_t>(std::max(share, 1)));
  }
  // PUB never blocks: a subscriber too slow to take it simply gets a later version.
  if (transport::SendFrame(weights, envelope.SerializeAsString())) ++counters_.published;
  counters_.version.store(learner_->version());
  counters_.success_rate.store(learner_->success_rate());
}

bool LearnerService::TakeSubscriptions(zmq::socket_t& weights) {
  bool joined = false;
  zmq::message_t message;
  // XPUB_VERBOSE passes every subscription, also a second one to the same topic: byte 1 then
  // the topic is a subscribe, byte 0 an unsubscribe.
  while (weights.recv(message, zmq::recv_flags::dontwait)) {
    if (message.size() >= 1 && static_cast<const uint8_t*>(message.data())[0] == 1) {
      ++counters_.subscribers;
      joined = true;
    }
  }
  return joined;
}

LearnerService::Verdict LearnerService::Admit(const TrajectoryMessage& m, std::string* why) {
  const auto key = std::make_pair(m.stamp().actor_id(), m.stamp().incarnation());
  const auto [it, fresh] = incarnations_.try_emplace(key);
  Incarnation& known = it->second;
  known.last_heard = std::chrono::steady_clock::now();
  const uint64_t sequence = m.stamp().sequence();
  if (!fresh && sequence < known.next_sequence) {
    // Below the highest number received: one that overtaken episodes left missing, or one
    // taken already (learning from it twice would weigh it double).
    const auto gap = known.missing.find(sequence);
    if (gap == known.missing.end()) {
      ++counters_.duplicates;
      *why = "a duplicate (sequence " + std::to_string(sequence) + " taken already, next " +
             std::to_string(known.next_sequence) + ")";
      return Verdict::kDuplicate;
    }
    ++counters_.reordered;
    known.missing.erase(gap);
  } else {
    // A gap after an incarnation's first episode is lost on the way unless it still comes
    // (ExpireMissing decides). Before its first one nothing is known: a learner that resumed
    // cannot tell what its predecessor took.
    const uint64_t from = fresh ? 0 : known.next_sequence;
    const uint64_t window = std::min<uint64_t>(sequence - from, kReorderWindow);
    if (!fresh) counters_.lost += sequence - from - window;  // too far back to wait for
    for (uint64_t s = sequence - window; s < sequence; ++s) {
      known.missing.emplace(s, Missing{known.last_heard, !fresh});
    }
    known.next_sequence = sequence + 1;
    while (known.missing.size() > kReorderWindow) {
      counters_.lost += known.missing.begin()->second.counts;
      known.missing.erase(known.missing.begin());
    }
    if (config_.reorder_wait.count() == 0) ExpireMissing(&known, known.last_heard, /*all=*/true);
  }
  try {
    learner_->CheckTrajectory(m);
  } catch (const InputError& e) {
    ++counters_.rejected;
    *why = e.what();
    return Verdict::kReject;
  }
  if (learner_->version() - m.trajectory().policy_version() > config_.max_policy_lag) {
    ++counters_.stale;
    RoleLogger("learner")->debug("stale: {} acted by version {} at version {}",
                                 transport::DescribeStamp(m.stamp()),
                                 m.trajectory().policy_version(), learner_->version());
    return Verdict::kStale;
  }
  return Verdict::kAdmit;
}

void LearnerService::Run(
    const std::atomic<bool>& stop,
    const std::function<void(const std::string&, const std::string&)>& on_bound) {
  zmq::socket_t trajectories =
      transport::MakeSocket(context_, zmq::socket_type::pull, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::xpub, config_.sockets);
  weights.set(zmq::sockopt::xpub_verbose, 1);
  const std::string trajectory_endpoint =
      transport::Bind(trajectories, config_.trajectory_endpoint, config_.sockets);
  const std::string weights_endpoint =
      transport::Bind(weights, config_.weights_endpoint, config_.sockets);
  if (on_bound) on_bound(trajectory_endpoint, weights_endpoint);
  Publish(weights);

  using Clock = std::chrono::steady_clock;
  RateLimitedLog dropped(RoleLogger("learner"));
  PeerWatch actors(RoleLogger("learner"), "trajectories at " + trajectory_endpoint,
                   config_.peer_timeout, config_.waiting_notice);
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.batch_episodes));
  Envelope envelope;
  transport::EnvelopeFault fault;
  auto last_publish = Clock::now();
  // Since when every trajectory that arrived was stale (while `stale_streak`).
  bool stale_streak = false;
  Clock::time_point stale_since;
  bool stale_warned = false;
  auto publish = [&] {
    Publish(weights);
    last_publish = Clock::now();
  };
  while (!stop.load() && !stop_requested_.load()) {
    if (config_.max_env_steps > 0 && counters_.env_steps.load() >= config_.max_env_steps) break;
    if (TakeSubscriptions(weights)) publish();
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(trajectories, &counters_.receive);
    const Clock::time_point now = Clock::now();
    // Subscribers that joined late or lost a message get the weights again now and then.
    if (now - last_publish > std::chrono::seconds(1)) publish();
    if (!frame) {
      actors.Check();
      continue;
    }
    ++counters_.received;
    if (const std::string problem =
            transport::ParseEnvelope(*frame, Envelope::kTrajectory, &envelope, &fault);
        !problem.empty()) {
      ++counters_.malformed;
      counters_.faults.Count(fault);
      dropped.Warn("dropped a malformed message", problem + ", from " + transport::PeerOf(*frame));
      continue;
    }
    actors.Heard();
    std::string why;
    const Verdict verdict = Admit(envelope.trajectory(), &why);
    if (verdict == Verdict::kReject || verdict == Verdict::kDuplicate) {
      dropped.Warn(
          verdict == Verdict::kDuplicate ? "dropped a trajectory" : "rejected a trajectory",
          transport::DescribeStamp(envelope.trajectory().stamp()) + ", from " +
              transport::PeerOf(*frame) + ": " + why);
      continue;
    }
    if (verdict == Verdict::kStale) {
      // An actor is acting on old weights: bring it up to date rather than keep dropping.
      if (now - last_publish > config_.stale_republish_interval) publish();
      if (!stale_streak) {
        stale_streak = true;
        stale_since = now;
      }
      if (!stale_warned && now - stale_since > config_.stale_warning) {
        stale_warned = true;
        RoleLogger("learner")->warn(
            "every trajectory for the last {} ms was stale (acted by weights more than {} "
            "versions older than version {}); {} stale so far, weights re-published {} times",
            config_.stale_warning.count(), config_.max_policy_lag, learner_->version(),
            counters_.stale.load(), counters_.published.load());
      }
      continue;
    }
    if (verdict != Verdict::kAdmit) continue;
    stale_streak = false;
    stale_warned = false;
    if (config_.record) config_.record(envelope.trajectory());
    batch.push_back(std::move(*envelope.mutable_trajectory()));
    if (static_cast<int>(batch.size()) < config_.batch_episodes) continue;
    const UpdateMetrics metrics = learner_->Update(batch);
    counters_.env_steps += static_cast<uint64_t>(metrics.states);
    batch.clear();
    publish();
    if (on_update_) on_update_(metrics);
  }
}

}  // namespace rilo::learner
