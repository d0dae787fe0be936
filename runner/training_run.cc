#include "runner/training_run.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <vector>

#include "common/error.h"
#include "common/file_util.h"
#include "learner/learner_service.h"
#include "runner/actor_fleet.h"
#include "runner/discriminator_stage.h"
#include "runner/learner_stage.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

// Removes a folder on scope exit unless dismissed: a run that fails before its folder holds a
// run leaves nothing behind.
class FolderCleanup {
 public:
  FolderCleanup(fs::path dir, bool armed) : dir_(std::move(dir)), armed_(armed) {}
  ~FolderCleanup() {
    std::error_code ignored;
    if (armed_) fs::remove_all(dir_, ignored);
  }
  FolderCleanup(const FolderCleanup&) = delete;
  FolderCleanup& operator=(const FolderCleanup&) = delete;
  void Dismiss() { armed_ = false; }

 private:
  fs::path dir_;
  bool armed_;
};

}  // namespace

TrainConfig StoredTrainConfig(const std::string& out) {
  const fs::path path = fs::path(out) / "config.pbtxt";
  if (!fs::exists(path)) throw InputError(out + " holds no run to resume (no config.pbtxt)");
  TrainConfig config;
  MergeTrainConfigFile(path.string(), &config);
  return config;
}

TrainingSummary RunTraining(const TrainConfig& requested, const TrainingRunOptions& options,
                            const std::atomic<bool>& stop) {
  ValidateTrainConfig(requested);
  TrainConfig config = requested;
  config.set_demos(AbsoluteDemosPath(config.demos()));
  if (options.out.empty()) throw InputError("a run folder (--out) is required");
  const fs::path out(options.out);
  const fs::path checkpoint_dir = out / "checkpoints";
  // A folder this call makes is removed again if the run fails before it holds a run.
  std::error_code exists_error;
  FolderCleanup cleanup(out, !fs::exists(out, exists_error));
  const RunFolderLock lock(options.out);
  if (options.resume) {
    TrainConfig stored = StoredTrainConfig(options.out);
    CheckResumeChanges(stored, config);
  } else if (const std::vector<std::string> files = RunFiles(options.out);
             !files.empty() && !options.overwrite) {
    std::string names;
    for (const std::string& f : files) names += (names.empty() ? "" : ", ") + f;
    throw InputError(options.out + " already holds run files (" + names +
                     "); resume it (--resume) or start over with --force, which deletes them");
  }
  zmq::context_t context;
  // A short trajectory queue keeps the policy lag small: when the learner falls behind, the
  // actors wait instead of acting on ever older weights (inproc capacity is both marks).
  transport::SocketOptions sockets;
  sockets.send_high_water_mark = std::max(1, config.batch_episodes() / 2);
  sockets.receive_high_water_mark = std::max(1, config.batch_episodes() / 2);
  // Every role stops when the learner's service ends (budget, stop or failure). Declared
  // before the stages that watch it; the stages go actors first, learner last, so that no
  // role's failure callback outlives the learner it stops.
  std::atomic<bool> roles_stop{false};
  LearnerStage learner(config, out, options.resume, options.log);  // reads, writes nothing
  std::unique_ptr<DiscriminatorStage> discriminator;
  if (!config.demos().empty()) {
    // Before anything is written to the run folder: demos that cannot be used (another env, a
    // damaged log) leave no half-made run behind.
    discriminator = std::make_unique<DiscriminatorStage>(
        config, context, sockets, learner::LearnerServiceConfig().trajectory_endpoint,
        checkpoint_dir, options.resume, options.log);
    std::fprintf(options.log,
                 "discriminator: %zu expert demos from %s, method %s, %s normalization%s\n",
                 discriminator->demos(), config.demos().c_str(), config.imitation_method().c_str(),
                 config.normalize().c_str(), config.self_explore() ? ", self-exploration" : "");
  }

  if (!options.resume) RemoveRunFiles(options.out);  // --force: the old run goes whole
  TrainingSummary summary;
  summary.resumed_from = learner.resumed_from();
  // Only now, with the checkpoint loaded: a refused resume leaves the stored config as it was.
  fs::create_directories(checkpoint_dir);
  WriteFileAtomically((out / "config.pbtxt").string(), FormatTrainConfig(config));
  cleanup.Dismiss();
  if (options.resume && learner.BudgetLearned()) {
    // A finished run stays as it is: no update past its budget.
    std::fprintf(options.log,
                 "the budget of %llu env steps is learned already; nothing to train (raise "
                 "--steps to continue)\n",
                 static_cast<unsigned long long>(config.env_steps()));
    summary.env_steps = learner.learned_steps();
    summary.version = learner.version();
    summary.success_rate = learner.success_rate();
    summary.discriminator = discriminator != nullptr;
    return summary;
  }

  ExtraMetrics discriminator_metrics;
  if (discriminator) {
    // The discriminator's latest scored batch: loss, accuracy on expert and learner pairs,
    // mean and spread of mu_t, and its update count.
    discriminator_metrics.columns = {"d_loss",  "d_expert_accuracy", "d_learner_accuracy",
                                     "mu_mean", "mu_stddev",         "d_updates"};
    discriminator_metrics.append = [&discriminator](std::vector<double>* row) {
      const discriminator::ScoreMetrics d = discriminator->latest();
      row->insert(row->end(),
                  {d.loss, d.expert_accuracy, d.learner_accuracy, d.mean_mu, d.stddev_mu,
                   static_cast<double>(discriminator->counters().updates.load())});
    };
  }
  ActorFleet actors(config, learner.version(), 0, config.actors());
  // The learner binds before any actor connects; a failing role stops the others.
  learner.Start(context, sockets, stop, options.progress, std::move(discriminator_metrics),
                [&roles_stop] { roles_stop.store(true); });
  std::string trajectory_endpoint = learner.trajectory_endpoint();
  if (discriminator) {
    // Actors push to the discriminator, which forwards to the learner.
    discriminator->Start(roles_stop, [&learner] { learner.RequestStop(); });
    trajectory_endpoint = discriminator->endpoint();
  }
  actors.Start(context, sockets, trajectory_endpoint, learner.weights_endpoint(), roles_stop,
               [&learner] { learner.RequestStop(); });
  learner.Join();  // rethrows a failure (the fleet and the discriminator stage stop on unwind)
  actors.Join();
  if (discriminator) discriminator->Join();

  const learner::LearnerServiceCounters& c = learner.counters();
  summary.env_steps = learner.learned_steps();
  summary.version = learner.version();
  summary.success_rate = learner.success_rate();
  summary.stopped = stop.load() || learner.learned_steps() < config.env_steps();
  summary.received = c.received.load();
  summary.malformed = c.malformed.load();
  summary.rejected = c.rejected.load();
  summary.stale = c.stale.load();
  summary.lost = c.lost.load();
  summary.published = c.published.load();
  if (discriminator) {
    const discriminator::DiscriminatorServiceCounters& d = discriminator->counters();
    summary.discriminator = true;
    summary.scored = d.scored.load();
    summary.passed = d.passed.load();
    summary.discriminator_malformed = d.malformed.load();
    summary.discriminator_rejected = d.rejected.load();
    summary.discriminator_updates = d.updates.load();
  }
  return summary;
}

}  // namespace rilo::runner
