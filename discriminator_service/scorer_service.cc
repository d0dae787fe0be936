#include "discriminator_service/scorer_service.h"

#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/logging.h"
#include "discriminator_service/episode_intake.h"
#include "rilo/messages.pb.h"

namespace rilo::discriminator {

ScorerService::ScorerService(zmq::context_t& context, ScorerServiceConfig config,
                             Discriminator* discriminator, Discriminator* previous)
    : context_(context),
      config_(std::move(config)),
      discriminator_(discriminator),
      previous_(previous) {
  if (config_.score_batch < 1) {
    throw InputError("scorer: score_batch = " + std::to_string(config_.score_batch) +
                     " is invalid; accepted: >= 1");
  }
}

namespace {

// Whether a message is queued at `socket` now.
bool Waiting(zmq::socket_t& socket) {
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  try {
    return zmq::poll(&item, 1, std::chrono::milliseconds(0)) > 0;
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
}

}  // namespace

bool ScorerService::TakeWeights(zmq::socket_t& weights) {
  bool heard = false;
  zmq::message_t frame;
  Envelope envelope;
  while (weights.recv(frame, zmq::recv_flags::dontwait)) {
    heard = true;
    if (frame.more() ||
        !transport::ParseEnvelope(frame, Envelope::kDiscriminatorUpdate, &envelope).empty()) {
      ++counters_.weights_malformed;
      continue;
    }
    const DiscriminatorUpdate& update = envelope.discriminator_update();
    const int64_t held = counters_.d_version.load();
    if (update.version() == held) continue;  // sent again: what it holds
    if (update.version() < held) {
      ++counters_.weights_ignored;
      continue;
    }
    // The newest becomes the previous copy; the new weights go into the other one.
    const bool keep_previous = previous_ != nullptr && held >= 0;
    if (keep_previous) std::swap(discriminator_, previous_);
    try {
      discriminator_->ApplyUpdate(update);
    } catch (const InputError& e) {
      if (keep_previous) std::swap(discriminator_, previous_);
      ++counters_.weights_malformed;
      RoleLogger("scorer")->warn("scorer {}: dropped D's weights: {}", config_.scorer_id, e.what());
      continue;
    }
    if (previous_ != nullptr && held < 0) previous_->ApplyUpdate(update);
    ++counters_.weights_applied;
    counters_.d_version.store(update.version());
  }
  return heard;
}

Discriminator* ScorerService::CopyFor(const TrajectoryMessage& m) {
  if (!m.has_discriminator_version() || discriminator_->updates() <= m.discriminator_version()) {
    return discriminator_;
  }
  if (previous_ == nullptr) return discriminator_;
  if (previous_->updates() > m.discriminator_version()) ++counters_.scored_late;
  return previous_;
}

void ScorerService::ScoreAndForward(std::vector<TrajectoryMessage>* batch, zmq::socket_t& learner,
                                    const std::atomic<bool>& stop, PeerWatch* learner_watch) {
  // Each episode with the copy of D it is due, in two groups.
  std::vector<TrajectoryMessage> older;
  std::vector<TrajectoryMessage> newest;
  for (TrajectoryMessage& m : *batch) {
    (CopyFor(m) == discriminator_ ? newest : older).push_back(std::move(m));
  }
  batch->clear();
  for (auto [group, d] : {std::pair{&newest, discriminator_}, std::pair{&older, previous_}}) {
    if (group->empty()) continue;
    const ScoreMetrics metrics = d->Score(group);
    counters_.scored += static_cast<uint64_t>(metrics.scored);
    counters_.passed += static_cast<uint64_t>(metrics.passed);
    ForwardAll(group, learner, stop, learner_watch, &counters_);
  }
}

void ScorerService::Run(const std::atomic<bool>& stop) {
  zmq::socket_t episodes = transport::MakeSocket(context_, zmq::socket_type::pull, config_.sockets);
  zmq::socket_t weights = transport::MakeSocket(context_, zmq::socket_type::sub, config_.sockets);
  zmq::socket_t learner = transport::MakeSocket(context_, zmq::socket_type::push, config_.sockets);
  weights.set(zmq::sockopt::conflate, 1);
  weights.set(zmq::sockopt::subscribe, "");
  transport::Connect(weights, config_.weights_endpoint, config_.sockets);
  transport::Connect(learner, config_.learner_endpoint, config_.sockets);

  const std::string who = "scorer " + std::to_string(config_.scorer_id);
  PeerWatch weights_watch(RoleLogger("scorer"),
                          "D's weights at " + config_.weights_endpoint + " (" + who + ")",
                          config_.peer_timeout, config_.waiting_notice);
  PeerWatch learner_watch(
      RoleLogger("scorer"),
      "room in the learner's queue at " + config_.learner_endpoint + " (" + who + ")",
      config_.peer_timeout, config_.waiting_notice);
  // No episode is taken before the first weights: until then it would wait in this scorer's
  // queue while another scorer could score it.
  while (counters_.d_version.load() < 0) {
    if (stop.load()) return;
    zmq::pollitem_t item{weights.handle(), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, config_.sockets.receive_timeout);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    if (TakeWeights(weights)) weights_watch.Heard();
    weights_watch.Check();
  }
  RoleLogger("scorer")->info("{}: scoring with D's weights of update {}", who,
                             counters_.d_version.load());
  transport::Connect(episodes, config_.episodes_endpoint, config_.sockets);
  counters_.taking_episodes.store(true);

  RateLimitedLog dropped(RoleLogger("scorer"));
  std::vector<TrajectoryMessage> batch;
  batch.reserve(static_cast<size_t>(config_.score_batch));
  Envelope envelope;
  while (!stop.load()) {
    if (TakeWeights(weights)) weights_watch.Heard();
    weights_watch.Check();
    std::optional<zmq::message_t> frame = transport::ReceiveFrame(episodes, &counters_.receive);
    if (frame && TakeEpisode(*frame, *discriminator_, &counters_, &dropped, &envelope)) {
      batch.push_back(std::move(*envelope.mutable_trajectory()));
    }
    // What has arrived is scored without waiting for a whole batch: D trains elsewhere, and
    // the episodes in flight are few (the actors' bound is shared by every scorer's queue).
    if (!batch.empty() &&
        (static_cast<int>(batch.size()) >= config_.score_batch || !Waiting(episodes))) {
      ScoreAndForward(&batch, learner, stop, &learner_watch);
    }
  }
  counters_.unsent += batch.size();
}

}  // namespace rilo::discriminator
