#include "runner/scorer_pool.h"

#include <string>

#include "common/rng.h"
#include "runner/train_config.h"

namespace rilo::runner {

ScorerPool::ScorerPool(const TrainConfig& config, int first_id, int count)
    : first_id_(first_id), score_batch_(config.discriminator_batch()) {
  const env::EnvConfig grid = EnvConfigOf(config);
  for (int i = first_id; i < first_id + count; ++i) {
    discriminator::DiscriminatorConfig d = DiscriminatorConfigOf(config);
    d.seed = DeriveSeed(d.seed, 1000 + static_cast<uint64_t>(i));
    copies_.push_back(discriminator::Discriminator::ForScoring(grid, d));
    previous_.push_back(discriminator::Discriminator::ForScoring(grid, d));
  }
}

ScorerPool::~ScorerPool() { Stop(); }

void ScorerPool::Stop() {
  if (stop_ != nullptr) stop_->store(true);
  threads_.JoinThreads();
}

void ScorerPool::Start(zmq::context_t& context, const transport::SocketOptions& sockets,
                       const RoleEndpoints& endpoints, std::atomic<bool>& stop,
                       std::function<void()> on_failure) {
  stop_ = &stop;
  for (size_t i = 0; i < copies_.size(); ++i) {
    discriminator::ScorerServiceConfig c;
    c.episodes_endpoint = endpoints.scoring;
    c.weights_endpoint = endpoints.discriminator_weights;
    c.learner_endpoint = endpoints.scored_trajectories;
    c.score_batch = score_batch_;
    c.scorer_id = first_id_ + static_cast<int>(i);
    c.sockets = sockets;
    c.peer_timeout = endpoints.peer_timeout;
    services_.push_back(std::make_unique<discriminator::ScorerService>(context, c, copies_[i].get(),
                                                                       previous_[i].get()));
  }
  for (size_t i = 0; i < services_.size(); ++i) {
    const std::string id = std::to_string(first_id_ + static_cast<int>(i));
    threads_.Spawn(
        "rilo-scorer-" + id, "scorer", "scorer " + id, stop,
        [this, &stop, i] { services_[i]->Run(stop); }, on_failure);
  }
}

void ScorerPool::Join() {
  stop_ = nullptr;  // the flag given to Start may end before this object does
  threads_.Join();
}

}  // namespace rilo::runner
