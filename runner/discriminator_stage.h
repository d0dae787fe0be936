// The discriminator role inside a training run: loads the expert demos, builds D (or restores
// it from the newest disc-*.pt checkpoint that loads), runs the DiscriminatorService on a
// thread of its own between the actors and the learner, checkpoints D from that thread every
// `checkpoint_every` D steps and once more when it stops, and keeps the latest scoring metrics
// for the learner's metrics rows. D and the learner checkpoint independently; a resumed run
// restores the newest checkpoint of each.
// Thread safety: construct, Start and Join on one thread; latest() from any thread.
#ifndef RILO_RUNNER_DISCRIMINATOR_STAGE_H_
#define RILO_RUNNER_DISCRIMINATOR_STAGE_H_

#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <zmq.hpp>

#include "discriminator_service/discriminator.h"
#include "discriminator_service/discriminator_service.h"
#include "rilo/train_config.pb.h"
#include "runner/counter_columns.h"
#include "runner/deployment.h"
#include "runner/learner_stage.h"
#include "runner/stream_recorder.h"

namespace rilo::runner {

class MetricsWriter;

class DiscriminatorStage {
 public:
  // Throws InputError for demos of another env, a damaged demo log, or (resume) no usable
  // D checkpoint when D checkpoints exist.
  // It binds endpoints.trajectories (the actors') and pushes to endpoints.scored_trajectories;
  // with endpoints.scorers it only trains D, and binds endpoints.scoring and
  // endpoints.discriminator_weights for the scorers (scorer_stage.h) instead.
  // With a `metrics_dir` (a discriminator process: RUN/discriminator) it writes a row per D
  // update there (metrics.csv and TensorBoard events; see MetricsColumns in the .cc), since
  // the learner's rows cannot hold its figures then.
  // Checkpoints go to <out>/checkpoints; a run that records learner_trajectories records them
  // here, to <out>/records, from Start on.
  DiscriminatorStage(const TrainConfig& config, zmq::context_t& context,
                     const transport::SocketOptions& sockets, const RoleEndpoints& endpoints,
                     const std::filesystem::path& out, bool resume, std::FILE* log,
                     std::filesystem::path metrics_dir = {});
  ~DiscriminatorStage();
  DiscriminatorStage(const DiscriminatorStage&) = delete;
  DiscriminatorStage& operator=(const DiscriminatorStage&) = delete;

  // Starts the service; returns once its actor-facing endpoint is bound (actors connect to
  // endpoint()). The service stops when `stop` is set; `on_failure` runs on the service
  // thread if it fails (to stop the rest of the run; Join rethrows the failure).
  void Start(const std::atomic<bool>& stop, std::function<void()> on_failure);
  // Waits for the service thread, writes the final checkpoint, closes the recording, rethrows
  // a failure (after the checkpoint when the failure is a lost peer: D is whole then).
  void Join();

  const std::string& endpoint() const { return endpoint_; }
  // The columns this stage adds to the learner's metrics rows in one process: D's latest
  // scored batch (loss, accuracy on expert and learner pairs, mean and spread of mu_t) and
  // its update count. `append` reads latest() and counters().
  ExtraMetrics Metrics() const;
  // The same columns for a learner whose discriminator is another process: NaN ("not known
  // here"; that process logs them), so that metrics.csv has one shape in either deployment.
  static ExtraMetrics UnknownMetrics();
  discriminator::ScoreMetrics latest() const;
  const discriminator::DiscriminatorServiceCounters& counters() const {
    return service_->counters();
  }
  size_t demos() const { return demos_; }
  // The learner_trajectories recording (null when the run does not record them).
  const StreamRecorder* recorder() const { return recorder_.get(); }

 private:
  void Checkpoint();

  int checkpoint_every_;
  int keep_checkpoints_;
  std::filesystem::path checkpoint_dir_;
  size_t demos_ = 0;
  std::unique_ptr<discriminator::Discriminator> discriminator_;
  std::unique_ptr<discriminator::DiscriminatorService> service_;
  std::string endpoint_;
  std::thread thread_;
  std::exception_ptr failure_;
  mutable std::mutex mutex_;
  discriminator::ScoreMetrics latest_;
  std::unique_ptr<MetricsWriter> metrics_;  // a discriminator process's own rows
  // Its intake counters in those rows (bound once the service exists).
  CounterColumns message_columns_{{"received", "malformed", "rejected", "forwarded"}};
  TrainConfig config_;
  std::filesystem::path out_;
  std::unique_ptr<StreamRecorder> recorder_;  // made by Start
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_DISCRIMINATOR_STAGE_H_
