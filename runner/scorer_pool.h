// The scorers of a training run (TrainConfig.discriminator_scorers): `count` ScorerServices
// with ids first_id.., each with a scoring-only copy of D on a thread of its own, taking
// episodes and D's weights from the discriminator and pushing scored episodes to the learner.
// The embedded run starts all of them; a scorer process (rilo scorer) starts one.
// Thread safety: construct, Start, Stop and Join on one thread; the destructor stops and joins.
#ifndef RILO_RUNNER_SCORER_POOL_H_
#define RILO_RUNNER_SCORER_POOL_H_

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include <zmq.hpp>

#include "discriminator_service/discriminator.h"
#include "discriminator_service/scorer_service.h"
#include "rilo/train_config.pb.h"
#include "runner/deployment.h"
#include "runner/role_threads.h"
#include "transport/socket.h"

namespace rilo::runner {

class ScorerPool {
 public:
  // Builds the scorers' copies of D (no sockets yet); each draws its pairs from a seed of its
  // own id.
  ScorerPool(const TrainConfig& config, int first_id, int count);
  ~ScorerPool();  // sets the stop flag given to Start and joins
  ScorerPool(const ScorerPool&) = delete;
  ScorerPool& operator=(const ScorerPool&) = delete;

  // Starts one thread per scorer, connected to endpoints.scoring, .discriminator_weights and
  // .scored_trajectories. They score until `stop` is set; one that fails logs why, sets
  // `stop` for the others and runs `on_failure`; Join rethrows the first failure.
  void Start(zmq::context_t& context, const transport::SocketOptions& sockets,
             const RoleEndpoints& endpoints, std::atomic<bool>& stop,
             std::function<void()> on_failure);
  void Stop();
  // Waits for every thread; rethrows the first failure. From here on the stop flag given to
  // Start is not touched (it may end before this object).
  void Join();

  const std::vector<std::unique_ptr<discriminator::ScorerService>>& services() const {
    return services_;
  }

 private:
  int first_id_;
  int score_batch_;
  // Each scorer's two copies of D: the newest weights and the ones before.
  std::vector<std::unique_ptr<discriminator::Discriminator>> copies_, previous_;
  std::vector<std::unique_ptr<discriminator::ScorerService>> services_;
  std::atomic<bool>* stop_ = nullptr;
  RoleThreads threads_;  // last: joined before the services go
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_SCORER_POOL_H_
