#include "discriminator_service/discriminator_service.h"

#include <string>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "discriminator_service/episode_intake.h"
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
  if (!config_.scoring_endpoint.empty() && config_.weights_endpoint.empty()) {
    throw InputError("discriminator service: a scoring endpoint needs a weights endpoint");
  }
}

void DiscriminatorService::ScoreAndForward(std::vector<TrajectoryMessage>* batch,
                                           zmq::socket_t& learner, const std::atomic<bool>& stop,
                                           PeerWatch* learner_watch) {
  const ScoreMetrics metrics = discriminator_->ScoreAndTrain(batch);
  counters_.scored += static_cast<uint64_t>(metrics.scored);
  counters_.passed += static_cast<uint64_t>(metrics.passed);
  counters_.updates.store(static_cast<uint64_t>(discriminator_->updates()));
  ForwardAll(batch, learner, stop, learner_watch, &counters_);
  if (on_score_ && metrics.scored > 0) on_score_(metrics);
}

void DiscriminatorService::Receive(zmq::socket_t& actors, const std::atomic<bool>& stop,
                                   PeerWatch* actors_watch,
                                   const std::function<void(Envelope&)>& take,
                                   const std::function<void()>& idle) {
  RateLimitedLog dropped(RoleLogger("discriminator"));
  Envelope envelope;
  while (!stop.load()) {
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(actors, &counters_.receive);
    if (!frame) {
      idle();
      actors_watch->Check();
      continue;
    }
    if (!TakeEpisode(*frame, *discriminator_, &counters_, &dropped, &envelope)) continue;
    actors_watch->Heard();
    if (config_.record) config_.record(envelope.trajectory());
    take(envelope);
  }
}

void DiscriminatorService::RunScoring(zmq::socket_t& actors, const std::atomic<bool>& stop,
                                      PeerWatch* actors_watch) {
  zmq::socket_t learner = transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  transport::Connect(learner, config_.learner_endpoint, config_.sockets);
  PeerWatch learner_watch(RoleLogger("discriminator"),
                          "room in the learner's queue at " + config_.learner_endpoint,
                          config_.peer_timeout, config_.waiting_notice);
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.score_batch));
  Receive(
      actors, stop, actors_watch,
      [&](Envelope& envelope) {
        batch.push_back(std::move(*envelope.mutable_trajectory()));
        if (static_cast<int>(batch.size()) >= config_.score_batch) {
          ScoreAndForward(&batch, learner, stop, &learner_watch);
        }
      },
      [&] {
        if (!batch.empty()) ScoreAndForward(&batch, learner, stop, &learner_watch);
      });
  counters_.unsent += batch.size();
}

void DiscriminatorService::Publish(zmq::socket_t& weights) {
  Envelope envelope;
  envelope.set_protocol_version(PROTOCOL_VERSION_1);
  discriminator_->WriteUpdate(envelope.mutable_discriminator_update());
  // PUB never blocks: a scorer too slow to take it gets a later version.
  if (transport::SendFrame(weights, envelope.SerializeAsString())) ++counters_.published;
}

void DiscriminatorService::Train(std::vector<TrajectoryMessage>* batch, zmq::socket_t& weights) {
  const ScoreMetrics metrics = discriminator_->Train(batch);
  batch->clear();
  counters_.updates.store(static_cast<uint64_t>(discriminator_->updates()));
  if (metrics.trained == 0) return;  // train_every: no step, no new weights
  Publish(weights);
  if (on_score_) on_score_(metrics);
}

void DiscriminatorService::RunTraining(zmq::socket_t& actors, const std::atomic<bool>& stop,
                                       PeerWatch* actors_watch,
                                       const std::function<void()>& on_bound) {
  zmq::socket_t scorers = transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::pub, config_.sockets);
  const std::string scoring = transport::Bind(scorers, config_.scoring_endpoint, config_.sockets);
  transport::Bind(weights, config_.weights_endpoint, config_.sockets);
  on_bound();
  PeerWatch scorers_watch(RoleLogger("discriminator"), "a scorer to take episodes at " + scoring,
                          config_.peer_timeout, config_.waiting_notice);
  Publish(weights);
  auto published = std::chrono::steady_clock::now();
  const auto republish = [&] {
    if (std::chrono::steady_clock::now() - published < config_.republish_every) return;
    Publish(weights);
    published = std::chrono::steady_clock::now();
  };
  // D trains on the learner episodes (tau = 1), a batch at a time; every episode goes on to
  // a scorer as it came, the bytes unchanged.
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.score_batch));
  Receive(
      actors, stop, actors_watch,
      [&](Envelope& envelope) {
        // Tagged with D's version now: the scorer scores it with D before the step that will
        // train on it. Scorers connect for episodes once they hold weights: keep sending them
        // meanwhile.
        envelope.mutable_trajectory()->set_discriminator_version(discriminator_->updates());
        if (!SendWaiting(scorers, envelope.SerializeAsString(), stop, &scorers_watch, republish)) {
          ++counters_.unsent;  // stopping
          return;
        }
        ++counters_.forwarded;
        if (envelope.trajectory().trajectory().tau()) {
          batch.push_back(std::move(*envelope.mutable_trajectory()));
          if (static_cast<int>(batch.size()) >= config_.score_batch) {
            Train(&batch, weights);
            published = std::chrono::steady_clock::now();
          }
        }
        republish();
      },
      [&] {
        if (!batch.empty()) {
          Train(&batch, weights);
          published = std::chrono::steady_clock::now();
        }
        republish();
      });
}

void DiscriminatorService::Run(const std::atomic<bool>& stop,
                               const std::function<void(const std::string&)>& on_bound) {
  zmq::socket_t actors = transport::MakeSocket(context_, zmq::socket_type::pull, config_.sockets);
  const std::string endpoint =
      transport::Bind(actors, config_.trajectory_endpoint, config_.sockets);
  PeerWatch actors_watch(RoleLogger("discriminator"), "trajectories at " + endpoint,
                         config_.peer_timeout, config_.waiting_notice);
  const auto bound = [&] {
    if (on_bound) on_bound(endpoint);
  };
  if (config_.scoring_endpoint.empty()) {
    bound();
    RunScoring(actors, stop, &actors_watch);
  } else {
    RunTraining(actors, stop, &actors_watch, bound);  // binds its own sockets first
  }
}

}  // namespace rilo::discriminator
