#include "discriminator_service/discriminator_service.h"

#include <string>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "rilo/messages.pb.h"
#include "transport/envelope.h"

namespace rilo::discriminator {

DiscriminatorService::DiscriminatorService(zmq::context_t& context,
                                           DiscriminatorServiceConfig config,
                                           Discriminator* discriminator, ScoreCallback on_score)
    : context_(context),
      config_(std::move(config)),
      discriminator_(discriminator),
      on_score_(std::move(on_score)) {
  if (config_.score_batch < 1) {
    throw InputError("discriminator service: score_batch = " + std::to_string(config_.score_batch) +
                     " is invalid; accepted: >= 1");
  }
}

void DiscriminatorService::ScoreAndForward(std::vector<TrajectoryMessage>* batch,
                                           zmq::socket_t& learner, const std::atomic<bool>& stop,
                                           PeerWatch* learner_watch) {
  const ScoreMetrics metrics = discriminator_->ScoreAndTrain(batch);
  counters_.scored += static_cast<uint64_t>(metrics.scored);
  counters_.passed += static_cast<uint64_t>(metrics.passed);
  counters_.updates.store(static_cast<uint64_t>(discriminator_->updates()));
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  for (size_t i = 0; i < batch->size(); ++i) {
    *envelope.mutable_trajectory() = std::move((*batch)[i]);
    const std::string bytes = envelope.SerializeAsString();
    // The learner's queue is short on purpose (it bounds the policy lag): wait for room.
    bool sent = false;
    learner_watch->Heard();
    while (!(sent = transport::SendFrame(learner, bytes)) && !stop.load()) {
      learner_watch->Check();
    }
    if (sent) {
      ++counters_.forwarded;
    } else {
      counters_.unsent += batch->size() - i;
      break;
    }
  }
  batch->clear();
  if (on_score_ && metrics.scored > 0) on_score_(metrics);
}

void DiscriminatorService::Run(const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& on_bound) {
  zmq::socket_t actors = transport::MakeSocket(context_, zmq::socket_type::pull, config_.sockets);
  zmq::socket_t learner = transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  const std::string endpoint =
      transport::Bind(actors, config_.trajectory_endpoint, config_.sockets);
  transport::Connect(learner, config_.learner_endpoint, config_.sockets);
  if (on_bound) on_bound(endpoint);

  RateLimitedLog dropped(RoleLogger("discriminator"));
  PeerWatch actors_watch(RoleLogger("discriminator"), "trajectories at " + endpoint,
                         config_.peer_timeout, config_.waiting_notice);
  PeerWatch learner_watch(RoleLogger("discriminator"),
                          "room in the learner's queue at " + config_.learner_endpoint,
                          config_.peer_timeout, config_.waiting_notice);
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.score_batch));
  Envelope envelope;
  transport::EnvelopeFault fault;
  while (!stop.load()) {
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(actors, &counters_.receive);
    if (!frame) {
      if (!batch.empty()) ScoreAndForward(&batch, learner, stop, &learner_watch);
      actors_watch.Check();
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
    try {
      discriminator_->CheckTrajectory(envelope.trajectory().trajectory());
    } catch (const InputError& e) {
      ++counters_.rejected;
      dropped.Warn("rejected a trajectory",
                   transport::DescribeStamp(envelope.trajectory().stamp()) + ", from " +
                       transport::PeerOf(*frame) + ": " + e.what());
      continue;
    }
    actors_watch.Heard();
    if (config_.record) config_.record(envelope.trajectory());
    batch.push_back(std::move(*envelope.mutable_trajectory()));
    if (static_cast<int>(batch.size()) >= config_.score_batch) {
      ScoreAndForward(&batch, learner, stop, &learner_watch);
    }
  }
  counters_.unsent += batch.size();
}

}  // namespace rilo::discriminator
