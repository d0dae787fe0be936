#include "runner/learner_stage.h"

#include <torch/torch.h>

#include <cmath>
#include <ctime>
#include <future>
#include <map>

#include "common/error.h"
#include "common/file_util.h"
#include "common/progress.h"
#include "common/thread_name.h"
#include "model/compute_threads.h"
#include "model/policy_snapshot.h"
#include "runner/checkpoint_files.h"
#include "runner/metrics_writer.h"
#include "runner/stream_recorder.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLearnerCheckpoint = "ckpt";

// The columns of every metrics row; imitation adds the learner's view of tau and r_imt.
std::vector<std::string> LearnerColumns(bool imitation) {
  std::vector<std::string> columns = {
      "env_steps",     "elapsed_s",    "states_per_s", "episodes",       "success", "v",
      "mean_length",   "mean_return",  "policy_loss",  "value_loss",     "entropy", "grad_norm",
      "learning_rate", "entropy_coef", "policy_lag",   "max_policy_lag", "cpu_s"};
  if (imitation) {
    columns.push_back("tau_rate");
    columns.push_back("imitation_return");
  }
  return columns;
}

// CPU seconds of every thread of this process since it started (clock_gettime's
// CLOCK_PROCESS_CPUTIME_ID): in `rilo train` the actors' and the discriminator's too.
double ProcessCpuSeconds() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

int64_t CounterOr(const std::map<std::string, int64_t>& counters, const std::string& name) {
  const auto it = counters.find(name);
  return it == counters.end() ? 0 : it->second;
}

}  // namespace

LearnerStage::LearnerStage(const TrainConfig& config, fs::path out, bool resume, std::FILE* log)
    : config_(config),
      out_(std::move(out)),
      checkpoint_dir_(out_ / "checkpoints"),
      resume_(resume) {
  model::UseOneComputeThread();
  const env::EnvConfig grid = EnvConfigOf(config_);
  const model::PolicyNetworkConfig network = NetworkConfigOf(config_);
  learner_ =
      std::make_unique<learner::Learner>(grid, network, LearnerConfigOf(config_), config_.seed());
  if (!resume_) return;
  std::map<std::string, int64_t> counters;
  const fs::path loaded = RestoreNewestCheckpoint(
      checkpoint_dir_, kLearnerCheckpoint, "learner",
      [&](const std::string& archive) {
        // Into a fresh learner first: a checkpoint that fails halfway leaves learner_ as it was.
        learner::Learner candidate(grid, network, LearnerConfigOf(config_), config_.seed());
        candidate.LoadCheckpoint(archive);
        counters = learner_->LoadCheckpoint(archive);
      },
      stderr);
  if (loaded.empty()) {
    throw DataError(out_.string() + " has no learner checkpoint (checkpoints/" +
                    kLearnerCheckpoint + "-*.pt); cannot resume");
  }
  learned_steps_ = static_cast<uint64_t>(CounterOr(counters, "env_steps"));
  earlier_ms_ = CounterOr(counters, "elapsed_ms");
  earlier_cpu_ms_ = CounterOr(counters, "cpu_ms");  // 0 from runs older than the column
  resumed_from_ = loaded.string();
  std::fprintf(log, "resuming from %s: version %lld, %llu env steps, v %.3f\n",
               resumed_from_.c_str(), static_cast<long long>(learner_->version()),
               static_cast<unsigned long long>(learned_steps_), learner_->success_rate());
}

LearnerStage::~LearnerStage() {
  if (!thread_.joinable()) return;
  RequestStop();
  thread_.join();
}

double LearnerStage::CpuSeconds() const {
  return 1e-3 * static_cast<double>(earlier_cpu_ms_) + ProcessCpuSeconds();
}

double LearnerStage::ElapsedSeconds() const {
  return 1e-3 * static_cast<double>(earlier_ms_) +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void LearnerStage::Checkpoint() {
  WriteCheckpointFile(
      checkpoint_dir_ / CheckpointFileName(kLearnerCheckpoint, learner_->version()),
      learner_->SaveCheckpoint(
          {{"env_steps", static_cast<int64_t>(learned_steps_)},
           {"elapsed_ms", static_cast<int64_t>(std::llround(1e3 * ElapsedSeconds()))},
           {"cpu_ms", static_cast<int64_t>(std::llround(1e3 * CpuSeconds()))}}));
  PruneCheckpointFiles(checkpoint_dir_, kLearnerCheckpoint, config_.keep_checkpoints());
  PolicyUpdate weights;
  learner_->MakePolicyUpdate(&weights);
  model::WriteSnapshot(
      (out_ / "policy.pb").string(),
      model::MakeSnapshot(EnvConfigOf(config_), NetworkConfigOf(config_), weights, learned_steps_));
  metrics_->Flush();
}

void LearnerStage::OnUpdate(const learner::UpdateMetrics& m) {
  learned_steps_ += static_cast<uint64_t>(m.states);
  const double session =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate =
      session > 0 ? static_cast<double>(learned_steps_ - start_steps_) / session : 0;
  std::vector<double> row = {static_cast<double>(learned_steps_),
                             ElapsedSeconds(),
                             rate,
                             static_cast<double>(m.episodes),
                             m.success,
                             m.v,
                             m.mean_length,
                             m.mean_return,
                             m.policy_loss,
                             m.value_loss,
                             m.entropy,
                             m.grad_norm,
                             m.learning_rate,
                             m.entropy_coef,
                             m.policy_lag,
                             static_cast<double>(m.max_policy_lag),
                             CpuSeconds()};
  if (!config_.demos().empty()) row.insert(row.end(), {m.tau_rate, m.mean_imitation_return});
  if (extra_.append) extra_.append(&row);
  message_columns_.Append(&row);
  metrics_->Write(m.version, row);
  if (m.version % config_.checkpoint_every() == 0) Checkpoint();
  if (progress_ && progress_->Due()) {
    char detail[160];
    std::snprintf(detail, sizeof detail, "update %lld, success %.3f, v %.3f, entropy %.2f",
                  static_cast<long long>(m.version), m.success, m.v, m.entropy);
    progress_->Update(learned_steps_, detail);
  }
}

void LearnerStage::Start(zmq::context_t& context, const transport::SocketOptions& sockets,
                         const RoleEndpoints& endpoints, const std::atomic<bool>& stop,
                         bool progress, ExtraMetrics extra, std::function<void()> on_exit) {
  extra_ = std::move(extra);
  std::vector<std::string> columns = LearnerColumns(!config_.demos().empty());
  columns.insert(columns.end(), extra_.columns.begin(), extra_.columns.end());
  const std::vector<std::string> message_columns = message_columns_.columns();
  columns.insert(columns.end(), message_columns.begin(), message_columns.end());
  metrics_ =
      std::make_unique<MetricsWriter>(out_.string(), columns, resume_ ? learner_->version() : -1);
  if (progress) {
    progress_ = std::make_unique<ProgressReporter>("train", config_.env_steps(), "steps");
    progress_->ResumeFrom(learned_steps_);
  }
  start_ = std::chrono::steady_clock::now();
  start_steps_ = learned_steps_;
  learner::LearnerServiceConfig service_config;
  service_config.batch_episodes = config_.batch_episodes();
  service_config.max_policy_lag = config_.max_policy_lag();
  service_config.max_env_steps =
      config_.env_steps() > learned_steps_ ? config_.env_steps() - learned_steps_ : 1;
  service_config.sockets = sockets;
  service_config.trajectory_endpoint = endpoints.BindAddress(endpoints.learner_trajectories());
  service_config.weights_endpoint = endpoints.BindAddress(endpoints.weights);
  service_config.peer_timeout = endpoints.peer_timeout;
  // One actor's bound, shared among all of them: more actors keep no more in flight (and so
  // add no policy lag) than one does.
  service_config.in_flight_episodes = endpoints.max_episodes_in_flight;
  // What the learner learns from: the actors' episodes, or the discriminator's scored ones.
  recorder_ = StreamRecorder::For(
      config_, out_, endpoints.imitation ? kRecordScoredTrajectories : kRecordLearnerTrajectories,
      "learner");
  service_config.record = StreamRecorder::Callback(recorder_.get());
  PrepareToBind(service_config.trajectory_endpoint);
  PrepareToBind(service_config.weights_endpoint);
  service_ = std::make_unique<learner::LearnerService>(
      context, service_config, learner_.get(),
      [this](const learner::UpdateMetrics& m) { OnUpdate(m); });
  const learner::LearnerServiceCounters& c = service_->counters();
  message_columns_.Bind(
      {&c.received, &c.malformed, &c.rejected, &c.stale, &c.lost, &c.duplicates, &c.reordered});

  // true once bound; false when the service failed before binding.
  auto bound = std::make_shared<std::promise<bool>>();
  std::future<bool> bound_future = bound->get_future();
  thread_ = std::thread([this, &stop, bound, on_exit = std::move(on_exit)] {
    NameThisThread("rilo-learner");
    try {
      service_->Run(stop, [&](const std::string& trajectories, const std::string& weights) {
        trajectory_endpoint_ = trajectories;
        weights_endpoint_ = weights;
        bound->set_value(true);
      });
    } catch (...) {
      failure_ = std::current_exception();
      try {
        bound->set_value(false);  // unblock Start if the failure came before binding
      } catch (const std::future_error&) {
      }
    }
    if (on_exit) on_exit();
  });
  if (!bound_future.get()) Join();  // failed before binding: rethrows
}

bool LearnerStage::SayIfBudgetLearned(std::FILE* log) const {
  if (!resume_ || !BudgetLearned()) return false;
  std::fprintf(log,
               "the budget of %llu env steps is learned already; nothing to train (raise "
               "--steps to continue)\n",
               static_cast<unsigned long long>(config_.env_steps()));
  return true;
}

void LearnerStage::Summarize(const std::atomic<bool>& stop, TrainingSummary* summary) const {
  summary->env_steps = learned_steps_;
  summary->version = learner_->version();
  summary->success_rate = learner_->success_rate();
  summary->stopped = stop.load() || learned_steps_ < config_.env_steps();
  summary->resumed_from = resumed_from_;
  if (!service_) return;
  const learner::LearnerServiceCounters& c = service_->counters();
  summary->received = c.received.load();
  summary->malformed = c.malformed.load();
  summary->rejected = c.rejected.load();
  summary->stale = c.stale.load();
  summary->lost = c.lost.load();
  summary->duplicates = c.duplicates.load();
  summary->reordered = c.reordered.load();
  summary->published = c.published.load();
}

void LearnerStage::RequestStop() {
  if (service_) service_->RequestStop();
}

void LearnerStage::Join() {
  if (thread_.joinable()) thread_.join();
  if (recorder_) recorder_->Close();
  if (failure_) {
    try {
      std::rethrow_exception(failure_);
    } catch (const PeerLost&) {
      Checkpoint();  // the learner is whole: a lost peer loses no learning
      throw;
    }
  }
  Checkpoint();
  if (progress_) progress_->Finish(learned_steps_);
}

}  // namespace rilo::runner
