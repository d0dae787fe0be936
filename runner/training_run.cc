#include "runner/training_run.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "actor/actor.h"
#include "actor/actor_service.h"
#include "common/error.h"
#include "common/file_util.h"
#include "common/progress.h"
#include "common/thread_name.h"
#include "learner/learner.h"
#include "learner/learner_service.h"
#include "model/compute_threads.h"
#include "model/policy_snapshot.h"
#include "runner/checkpoint_files.h"
#include "runner/discriminator_stage.h"
#include "runner/metrics_writer.h"
#include "runner/run_folder.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLearnerCheckpoint = "ckpt";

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
  const env::GridConfig grid = GridConfigOf(config);
  const model::PolicyNetworkConfig network = NetworkConfigOf(config);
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
  learner::LearnerServiceConfig service_config;
  std::unique_ptr<DiscriminatorStage> discriminator;
  if (!config.demos().empty()) {
    // Before anything is written to the run folder: demos that cannot be used (another env, a
    // damaged log) leave no half-made run behind.
    discriminator = std::make_unique<DiscriminatorStage>(
        config, context, sockets, service_config.trajectory_endpoint, checkpoint_dir,
        options.resume, options.log);
    std::fprintf(options.log,
                 "discriminator: %zu expert demos from %s, method %s, %s normalization%s\n",
                 discriminator->demos(), config.demos().c_str(), config.imitation_method().c_str(),
                 config.normalize().c_str(), config.self_explore() ? ", self-exploration" : "");
  }

  if (!options.resume) RemoveRunFiles(options.out);  // --force: the old run goes whole

  model::UseOneComputeThread();
  learner::Learner learner(grid, network, LearnerConfigOf(config), config.seed());
  TrainingSummary summary;
  uint64_t learned_steps = 0;
  int64_t earlier_ms = 0;  // training time of the runs this one resumes
  if (options.resume) {
    std::map<std::string, int64_t> counters;
    const fs::path loaded = LoadNewestCheckpoint(
        checkpoint_dir, kLearnerCheckpoint,
        [&](const std::string& archive) {
          // Into a fresh learner first: a checkpoint that fails halfway leaves `learner` as it was.
          learner::Learner candidate(grid, network, LearnerConfigOf(config), config.seed());
          candidate.LoadCheckpoint(archive);
          counters = learner.LoadCheckpoint(archive);
        },
        stderr);
    if (loaded.empty()) {
      throw DataError(options.out + " has no checkpoint that loads; cannot resume");
    }
    learned_steps =
        static_cast<uint64_t>(counters.count("env_steps") ? counters.at("env_steps") : 0);
    earlier_ms = counters.count("elapsed_ms") ? counters.at("elapsed_ms") : 0;
    summary.resumed_from = loaded.string();
    std::fprintf(options.log, "resuming from %s: version %lld, %llu env steps, v %.3f\n",
                 summary.resumed_from.c_str(), static_cast<long long>(learner.version()),
                 static_cast<unsigned long long>(learned_steps), learner.success_rate());
  }
  // Only now, with the checkpoint loaded: a refused resume leaves the stored config as it was.
  fs::create_directories(checkpoint_dir);
  WriteFileAtomically((out / "config.pbtxt").string(), FormatTrainConfig(config));
  cleanup.Dismiss();
  if (options.resume && learned_steps >= config.env_steps()) {
    // A finished run stays as it is: no update past its budget.
    std::fprintf(options.log,
                 "the budget of %llu env steps is learned already; nothing to train (raise "
                 "--steps to continue)\n",
                 static_cast<unsigned long long>(config.env_steps()));
    summary.env_steps = learned_steps;
    summary.version = learner.version();
    summary.success_rate = learner.success_rate();
    summary.discriminator = discriminator != nullptr;
    return summary;
  }

  const bool imitation = !config.demos().empty();
  std::vector<std::string> columns = {
      "env_steps",     "elapsed_s",    "states_per_s", "episodes",      "success", "v",
      "mean_length",   "mean_return",  "policy_loss",  "value_loss",    "entropy", "grad_norm",
      "learning_rate", "entropy_coef", "policy_lag",   "max_policy_lag"};
  if (imitation) {
    // The imitation stage: tau, r_imt per imitated episode, and the discriminator's latest
    // scored batch (loss, accuracy on expert and learner pairs, mean and spread of mu_t).
    for (const char* c : {"tau_rate", "imitation_return", "d_loss", "d_expert_accuracy",
                          "d_learner_accuracy", "mu_mean", "mu_stddev", "d_updates"}) {
      columns.push_back(c);
    }
  }
  MetricsWriter metrics(options.out, columns, options.resume ? learner.version() : -1);

  const auto start = std::chrono::steady_clock::now();
  // Training time over all the runs of this folder (what elapsed_s in metrics.csv counts).
  auto elapsed_seconds = [&] {
    return 1e-3 * static_cast<double>(earlier_ms) +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  PolicyUpdate weights;
  auto checkpoint = [&] {
    WriteCheckpointFile(
        checkpoint_dir / CheckpointFileName(kLearnerCheckpoint, learner.version()),
        learner.SaveCheckpoint(
            {{"env_steps", static_cast<int64_t>(learned_steps)},
             {"elapsed_ms", static_cast<int64_t>(std::llround(1e3 * elapsed_seconds()))}}));
    PruneCheckpointFiles(checkpoint_dir, kLearnerCheckpoint, config.keep_checkpoints());
    learner.MakePolicyUpdate(&weights);
    model::WriteSnapshot((out / "policy.pb").string(),
                         model::MakeSnapshot(grid, network, weights, learned_steps));
    metrics.Flush();
  };

  ProgressReporter progress("train", config.env_steps(), "steps");
  progress.ResumeFrom(learned_steps);
  const uint64_t start_steps = learned_steps;
  service_config.batch_episodes = config.batch_episodes();
  service_config.max_policy_lag = config.max_policy_lag();
  service_config.max_env_steps =
      config.env_steps() > learned_steps ? config.env_steps() - learned_steps : 1;
  service_config.sockets = sockets;
  learner::LearnerService service(
      context, service_config, &learner, [&](const learner::UpdateMetrics& m) {
        learned_steps += static_cast<uint64_t>(m.states);
        const double session =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double rate =
            session > 0 ? static_cast<double>(learned_steps - start_steps) / session : 0;
        std::vector<double> row = {static_cast<double>(learned_steps),
                                   elapsed_seconds(),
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
                                   static_cast<double>(m.max_policy_lag)};
        if (discriminator) {
          const discriminator::ScoreMetrics d = discriminator->latest();
          row.insert(row.end(), {m.tau_rate, m.mean_imitation_return, d.loss, d.expert_accuracy,
                                 d.learner_accuracy, d.mean_mu, d.stddev_mu,
                                 static_cast<double>(discriminator->counters().updates.load())});
        }
        metrics.Write(m.version, row);
        if (m.version % config.checkpoint_every() == 0) checkpoint();
        if (options.progress && progress.Due()) {
          char detail[160];
          std::snprintf(detail, sizeof detail, "update %lld, success %.3f, v %.3f, entropy %.2f",
                        static_cast<long long>(m.version), m.success, m.v, m.entropy);
          progress.Update(learned_steps, detail);
        }
      });

  std::atomic<bool> actors_stop{false};
  std::vector<std::unique_ptr<actor::Actor>> actors;
  std::vector<std::unique_ptr<actor::ActorService>> actor_services;
  for (int i = 0; i < config.actors(); ++i) {
    actor::ActorConfig actor_config = ActorConfigOf(config, i);
    // A resumed run's actors draw new episodes, not a replay of the first run's.
    actor_config.seed = DeriveSeed(config.seed(), static_cast<uint64_t>(learner.version()));
    actors.push_back(std::make_unique<actor::Actor>(actor_config, network));
  }
  // The learner binds before any actor connects; every thread catches at its top and stops
  // the others.
  std::promise<void> bound;
  std::exception_ptr failure;
  std::thread learner_thread([&] {
    NameThisThread("rilo-learner");
    try {
      service.Run(stop, [&](const std::string&, const std::string&) { bound.set_value(); });
    } catch (...) {
      failure = std::current_exception();
      try {
        bound.set_value();  // unblock the caller if the failure came before binding
      } catch (const std::future_error&) {
      }
    }
    actors_stop.store(true);
  });
  bound.get_future().wait();
  actor::ActorServiceConfig actor_service_config;
  actor_service_config.sockets = sockets;
  actor_service_config.trajectory_endpoint = service_config.trajectory_endpoint;
  if (discriminator) {
    // Actors push to the discriminator, which forwards to the learner.
    try {
      discriminator->Start(actors_stop, [&] { service.RequestStop(); });
    } catch (...) {
      service.RequestStop();
      learner_thread.join();
      throw;
    }
    actor_service_config.trajectory_endpoint = discriminator->endpoint();
  }
  for (auto& a : actors) {
    actor_services.push_back(
        std::make_unique<actor::ActorService>(context, actor_service_config, a.get()));
  }
  std::vector<std::thread> threads;
  for (auto& svc : actor_services) {
    threads.emplace_back([&, s = svc.get(), id = threads.size()] {
      NameThisThread("rilo-actor-" + std::to_string(id));
      try {
        s->Run(actors_stop);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "rilo: actor failed: %s\n", e.what());
        service.RequestStop();
      }
    });
  }
  learner_thread.join();
  actors_stop.store(true);
  for (std::thread& t : threads) t.join();
  if (discriminator) discriminator->Join();
  if (failure) std::rethrow_exception(failure);
  checkpoint();
  if (options.progress) progress.Finish(learned_steps);

  const learner::LearnerServiceCounters& c = service.counters();
  summary.env_steps = learned_steps;
  summary.version = learner.version();
  summary.success_rate = learner.success_rate();
  summary.stopped = stop.load() || learned_steps < config.env_steps();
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
