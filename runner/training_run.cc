#include "runner/training_run.h"

#include <filesystem>
#include <memory>

#include "common/error.h"
#include "runner/actor_fleet.h"
#include "runner/deployment.h"
#include "runner/discriminator_stage.h"
#include "runner/learner_stage.h"
#include "runner/run_folder.h"
#include "runner/scorer_pool.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;

TrainingSummary RunTraining(const TrainConfig& requested, const TrainingRunOptions& options,
                            const std::atomic<bool>& stop) {
  ValidateTrainConfig(requested);
  TrainConfig config = requested;
  config.set_demos(AbsoluteDemosPath(config.demos()));
  if (options.out.empty()) throw InputError("a run folder (--out) is required");
  const fs::path out(options.out);
  RunFolderSession session(options.out, config, options.resume, options.overwrite);
  zmq::context_t context;
  const transport::SocketOptions sockets = RoleSocketOptions(config);
  // Every role stops when the learner's service ends (budget, stop or failure). Declared
  // before the stages that watch it; the stages go actors first, learner last, so that no
  // role's failure callback outlives the learner it stops.
  std::atomic<bool> roles_stop{false};
  const RoleEndpoints endpoints =
      InprocEndpoints(!config.demos().empty(), config.discriminator_scorers());
  LearnerStage learner(config, out, options.resume, options.log);  // reads, writes nothing
  std::unique_ptr<DiscriminatorStage> discriminator;
  if (!config.demos().empty()) {
    // Before anything is written to the run folder: demos that cannot be used (another env, a
    // damaged log) leave no half-made run behind.
    discriminator = std::make_unique<DiscriminatorStage>(config, context, sockets, endpoints, out,
                                                         options.resume, options.log);
    std::fprintf(
        options.log, "discriminator: %zu expert demos from %s, method %s, %s normalization%s%s\n",
        discriminator->demos(), config.demos().c_str(), config.imitation_method().c_str(),
        config.normalize().c_str(), config.self_explore() ? ", self-exploration" : "",
        endpoints.scorers > 0 ? (", " + std::to_string(endpoints.scorers) + " scorers").c_str()
                              : "");
  }

  session.ClearOldRun();  // --force: the old run goes whole
  TrainingSummary summary;
  summary.discriminator = discriminator != nullptr;
  // Only now, with the checkpoint loaded: a refused resume leaves the stored config as it was.
  session.Commit(config);
  if (learner.SayIfBudgetLearned(options.log)) {  // a finished run stays as it is
    learner.Summarize(stop, &summary);
    return summary;
  }

  ExtraMetrics discriminator_metrics;
  if (discriminator) discriminator_metrics = discriminator->Metrics();
  ActorFleet actors(config, static_cast<uint64_t>(learner.version()), 0, config.actors());
  ScorerPool scorers(config, 0, endpoints.scorers);
  // The learner binds before any actor connects; a failing role stops the others.
  learner.Start(context, sockets, endpoints, stop, options.progress,
                std::move(discriminator_metrics), [&roles_stop] { roles_stop.store(true); });
  // Actors push to the discriminator, which forwards to the learner.
  if (discriminator) discriminator->Start(roles_stop, [&learner] { learner.RequestStop(); });
  scorers.Start(context, sockets, endpoints, roles_stop, [&learner] { learner.RequestStop(); });
  actors.Start(context, sockets, endpoints, roles_stop, [&learner] { learner.RequestStop(); });
  learner.Join();  // rethrows a failure (the fleet and the discriminator stage stop on unwind)
  actors.Join();
  scorers.Join();
  if (discriminator) discriminator->Join();

  learner.Summarize(stop, &summary);
  if (discriminator) {
    const discriminator::DiscriminatorServiceCounters& d = discriminator->counters();
    summary.scored = d.scored.load();
    summary.passed = d.passed.load();
    for (const auto& scorer : scorers.services()) {
      summary.scored += scorer->counters().scored.load();
      summary.passed += scorer->counters().passed.load();
    }
    summary.discriminator_malformed = d.malformed.load();
    summary.discriminator_rejected = d.rejected.load();
    summary.discriminator_updates = d.updates.load();
  }
  return summary;
}

}  // namespace rilo::runner
