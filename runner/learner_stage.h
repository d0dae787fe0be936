// The learner role of a training run: builds the Learner (or restores it from the newest
// ckpt-*.pt that loads), runs the LearnerService on a thread of its own, writes a metrics row
// per update (metrics.csv and TensorBoard), checkpoints every `checkpoint_every` updates and
// once more at the end, and keeps policy.pb current for eval and demos. The embedded run
// (training_run.h) starts it beside DiscriminatorStage and ActorFleet; a learner daemon runs
// it alone.
// Thread safety: construct, Start and Join on one thread; RequestStop and counters() from any.
#ifndef RILO_RUNNER_LEARNER_STAGE_H_
#define RILO_RUNNER_LEARNER_STAGE_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "learner/learner.h"
#include "learner/learner_service.h"
#include "rilo/train_config.pb.h"
#include "runner/counter_columns.h"
#include "runner/deployment.h"
#include "runner/training_run.h"
#include "transport/socket.h"

namespace rilo {
class ProgressReporter;
}  // namespace rilo

namespace rilo::runner {

class MetricsWriter;
class StreamRecorder;

// Columns another role adds to each metrics row (the discriminator's, in the embedded run):
// `append` is called on the learner's thread once per row and appends one value per name.
struct ExtraMetrics {
  std::vector<std::string> columns;
  std::function<void(std::vector<double>*)> append;
};

class LearnerStage {
 public:
  // With `resume`, restores the newest learner checkpoint in <out>/checkpoints that loads;
  // throws DataError when none does. Writes nothing to the folder.
  LearnerStage(const TrainConfig& config, std::filesystem::path out, bool resume, std::FILE* log);
  ~LearnerStage();  // stops and joins the service thread if Join was not reached
  LearnerStage(const LearnerStage&) = delete;
  LearnerStage& operator=(const LearnerStage&) = delete;

  // Env steps learned so far (those of the restored checkpoint before Start).
  uint64_t learned_steps() const { return learned_steps_; }
  bool BudgetLearned() const { return learned_steps_ >= config_.env_steps(); }
  int64_t version() const { return learner_->version(); }
  double success_rate() const { return learner_->success_rate(); }
  const std::string& resumed_from() const { return resumed_from_; }
  // A resumed run whose budget is learned trains nothing: says so on `log`; true then.
  bool SayIfBudgetLearned(std::FILE* log) const;
  // What this session did: steps, version, v, whether it stopped before the budget (`stop`
  // set, or a lost peer), where it resumed from, and the service's message counters (zero if
  // it never started). The discriminator's fields are left as they are.
  void Summarize(const std::atomic<bool>& stop, TrainingSummary* summary) const;

  // Opens the metrics files (a resume drops rows past the restored version) and starts the
  // service with `sockets`; returns once its endpoints are bound. The service ends at the
  // budget, when `stop` is set, or on a failure; then it runs `on_exit` on its thread.
  // It binds endpoints.learner_trajectories() and endpoints.weights.
  void Start(zmq::context_t& context, const transport::SocketOptions& sockets,
             const RoleEndpoints& endpoints, const std::atomic<bool>& stop, bool progress,
             ExtraMetrics extra, std::function<void()> on_exit);
  void RequestStop();
  // Waits for the service thread, rethrows its failure, writes the final checkpoint.
  void Join();

  const std::string& trajectory_endpoint() const { return trajectory_endpoint_; }
  const std::string& weights_endpoint() const { return weights_endpoint_; }
  const learner::LearnerServiceCounters& counters() const { return service_->counters(); }
  // The recording of the stream the learner learns from (null when not recorded).
  const StreamRecorder* recorder() const { return recorder_.get(); }

 private:
  void OnUpdate(const learner::UpdateMetrics& m);
  void Checkpoint();
  double ElapsedSeconds() const;
  // The CPU time of the runs this one resumes and of this process so far (all its threads).
  double CpuSeconds() const;

  TrainConfig config_;
  std::filesystem::path out_;
  std::filesystem::path checkpoint_dir_;
  bool resume_;
  std::unique_ptr<learner::Learner> learner_;
  uint64_t learned_steps_ = 0;
  uint64_t start_steps_ = 0;
  int64_t earlier_ms_ = 0;      // training time of the runs this one resumes
  int64_t earlier_cpu_ms_ = 0;  // their CPU time
  std::string resumed_from_;
  std::chrono::steady_clock::time_point start_;
  ExtraMetrics extra_;
  // The service's intake counters, per row (bound once the service exists).
  CounterColumns message_columns_{
      {"received", "malformed", "rejected", "stale", "lost", "duplicates", "reordered"}};
  std::unique_ptr<MetricsWriter> metrics_;
  std::unique_ptr<ProgressReporter> progress_;
  std::unique_ptr<StreamRecorder> recorder_;  // what the learner learns from, when recorded
  std::unique_ptr<learner::LearnerService> service_;
  std::string trajectory_endpoint_;
  std::string weights_endpoint_;
  std::thread thread_;
  std::exception_ptr failure_;
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_LEARNER_STAGE_H_
