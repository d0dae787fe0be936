#include "runner/discriminator_stage.h"

#include <future>
#include <limits>
#include <memory>

#include "common/error.h"
#include "common/thread_name.h"
#include "runner/checkpoint_files.h"
#include "runner/metrics_writer.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace {

constexpr const char* kDiscriminatorCheckpoint = "disc";

// What D's latest scored batch says: loss, accuracy on expert and learner pairs, the mean and
// spread of mu_t. Both the learner's rows (embedded) and a discriminator process's own start so.
std::vector<std::string> ScoreColumns() {
  return {"d_loss", "d_expert_accuracy", "d_learner_accuracy", "mu_mean", "mu_stddev"};
}

// A discriminator process's own rows, one per D update, then its message counters.
std::vector<std::string> ProcessMetricsColumns(const CounterColumns& messages) {
  std::vector<std::string> columns = ScoreColumns();
  columns.insert(columns.end(), {"imitation_reward", "scored", "passed"});
  const std::vector<std::string> counted = messages.columns();
  columns.insert(columns.end(), counted.begin(), counted.end());
  return columns;
}

}  // namespace

DiscriminatorStage::DiscriminatorStage(const TrainConfig& config, zmq::context_t& context,
                                       const transport::SocketOptions& sockets,
                                       const RoleEndpoints& endpoints,
                                       const std::filesystem::path& out, bool resume,
                                       std::FILE* log, std::filesystem::path metrics_dir)
    : checkpoint_every_(config.checkpoint_every()),
      keep_checkpoints_(config.keep_checkpoints()),
      checkpoint_dir_(out / "checkpoints"),
      config_(config),
      out_(out) {
  const env::EnvConfig grid = EnvConfigOf(config);
  std::vector<Trajectory> demos = discriminator::LoadExpertDemos(config.demos(), grid);
  demos_ = demos.size();
  discriminator_ = std::make_unique<discriminator::Discriminator>(
      grid, DiscriminatorConfigOf(config), std::move(demos));
  if (resume) {
    const std::filesystem::path loaded = RestoreNewestCheckpoint(
        checkpoint_dir_, kDiscriminatorCheckpoint, "discriminator",
        [&](const std::string& archive) { discriminator_->LoadCheckpoint(archive); }, stderr);
    if (!loaded.empty()) {
      std::fprintf(log, "discriminator resumed from %s: %lld updates\n", loaded.c_str(),
                   static_cast<long long>(discriminator_->updates()));
    }
  }
  if (!metrics_dir.empty()) {
    std::filesystem::create_directories(metrics_dir);
    // A resume drops rows past the restored D (written after its last checkpoint).
    metrics_ = std::make_unique<MetricsWriter>(
        metrics_dir.string(), ProcessMetricsColumns(message_columns_),
        resume ? static_cast<int64_t>(discriminator_->updates()) : -1);
  }
  discriminator::DiscriminatorServiceConfig service_config;
  service_config.trajectory_endpoint = endpoints.BindAddress(endpoints.trajectories);
  service_config.learner_endpoint = endpoints.scored_trajectories;
  service_config.peer_timeout = endpoints.peer_timeout;
  PrepareToBind(service_config.trajectory_endpoint);
  if (endpoints.scorers > 0) {  // the scorers score; this stage trains D
    service_config.scoring_endpoint = endpoints.BindAddress(endpoints.scoring);
    service_config.weights_endpoint = endpoints.BindAddress(endpoints.discriminator_weights);
    PrepareToBind(service_config.scoring_endpoint);
    PrepareToBind(service_config.weights_endpoint);
  }
  service_config.score_batch = config.discriminator_batch();
  service_config.sockets = sockets;
  service_config.record = [this](const TrajectoryMessage& m) {
    if (recorder_) recorder_->Record(m);
  };
  service_ = std::make_unique<discriminator::DiscriminatorService>(
      context, service_config, discriminator_.get(), [this](discriminator::ScoreMetrics m) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (m.trained == 0) {  // scored only (train_every): the loss is the last step's
            m.loss = latest_.loss;
            m.expert_accuracy = latest_.expert_accuracy;
          }
          latest_ = m;
        }
        if (m.trained == 0) return;  // a row and a checkpoint per D update
        if (metrics_) {
          std::vector<double> row = {m.loss,
                                     m.expert_accuracy,
                                     m.learner_accuracy,
                                     m.mean_mu,
                                     m.stddev_mu,
                                     m.imitation_reward,
                                     static_cast<double>(m.scored),
                                     static_cast<double>(m.passed)};
          message_columns_.Append(&row);
          metrics_->Write(discriminator_->updates(), row);
        }
        if (discriminator_->updates() % checkpoint_every_ == 0) Checkpoint();
      });
  const discriminator::DiscriminatorServiceCounters& c = service_->counters();
  message_columns_.Bind({&c.received, &c.malformed, &c.rejected, &c.forwarded});
}

DiscriminatorStage::~DiscriminatorStage() {
  if (thread_.joinable()) thread_.join();
}

void DiscriminatorStage::Checkpoint() {
  if (metrics_) metrics_->Flush();
  WriteCheckpointFile(
      checkpoint_dir_ / CheckpointFileName(kDiscriminatorCheckpoint, discriminator_->updates()),
      discriminator_->SaveCheckpoint());
  PruneCheckpointFiles(checkpoint_dir_, kDiscriminatorCheckpoint, keep_checkpoints_);
}

void DiscriminatorStage::Start(const std::atomic<bool>& stop, std::function<void()> on_failure) {
  recorder_ = StreamRecorder::For(config_, out_, kRecordLearnerTrajectories, "discriminator");
  auto bound = std::make_shared<std::promise<std::string>>();
  std::future<std::string> endpoint = bound->get_future();
  thread_ = std::thread([this, &stop, bound, on_failure = std::move(on_failure)] {
    NameThisThread("rilo-disc");
    try {
      service_->Run(stop, [&](const std::string& e) { bound->set_value(e); });
    } catch (...) {
      failure_ = std::current_exception();
      try {
        bound->set_value("");  // unblock Start if the failure came before binding
      } catch (const std::future_error&) {
      }
      if (on_failure) on_failure();
    }
  });
  endpoint_ = endpoint.get();
  if (endpoint_.empty()) Join();  // rethrows the failure
}

void DiscriminatorStage::Join() {
  if (thread_.joinable()) thread_.join();
  if (recorder_) recorder_->Close();
  if (failure_) {
    try {
      std::rethrow_exception(failure_);
    } catch (const PeerLost&) {
      Checkpoint();
      throw;
    }
  }
  Checkpoint();
}

namespace {

std::vector<std::string> MetricsColumns() {
  std::vector<std::string> columns = ScoreColumns();
  columns.push_back("d_updates");
  return columns;
}

}  // namespace

ExtraMetrics DiscriminatorStage::Metrics() const {
  ExtraMetrics m;
  m.columns = MetricsColumns();
  m.append = [this](std::vector<double>* row) {
    const discriminator::ScoreMetrics d = latest();
    row->insert(row->end(), {d.loss, d.expert_accuracy, d.learner_accuracy, d.mean_mu, d.stddev_mu,
                             static_cast<double>(counters().updates.load())});
  };
  return m;
}

ExtraMetrics DiscriminatorStage::UnknownMetrics() {
  ExtraMetrics m;
  m.columns = MetricsColumns();
  m.append = [n = m.columns.size()](std::vector<double>* row) {
    row->insert(row->end(), n, std::numeric_limits<double>::quiet_NaN());
  };
  return m;
}

discriminator::ScoreMetrics DiscriminatorStage::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

}  // namespace rilo::runner
