#include "runner/role_processes.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <random>

#include <zmq.hpp>

#include "common/error.h"
#include "common/logging.h"
#include "runner/actor_fleet.h"
#include "runner/deployment.h"
#include "runner/discriminator_stage.h"
#include "runner/heartbeat.h"
#include "runner/learner_stage.h"
#include "runner/run_folder.h"
#include "runner/scorer_pool.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

// Validated, with the demos path absolute; the run folder required.
TrainConfig Checked(const TrainConfig& requested, const RoleProcessOptions& options) {
  if (options.out.empty()) throw InputError("a run folder (--out) is required");
  ValidateTrainConfig(requested);
  TrainConfig config = requested;
  config.set_demos(AbsoluteDemosPath(config.demos()));
  if (!config.deployment().curve_keys().empty()) {
    config.mutable_deployment()->set_curve_keys(
        fs::absolute(config.deployment().curve_keys()).lexically_normal().string());
  }
  return config;
}

// The role's sockets between processes: its socket options with its CURVE keys (read before
// anything starts: a missing key file is a config error); for a server also the ZAP handler,
// made in `context` before any socket binds, kept in `zap`.
transport::SocketOptions SecuredSockets(const TrainConfig& config, const std::string& role,
                                        zmq::context_t& context,
                                        std::unique_ptr<transport::ZapAuthenticator>* zap) {
  transport::SocketOptions sockets = RoleSocketOptions(config);
  sockets.curve = RoleSecurity(config, role);
  if (sockets.curve == nullptr) return sockets;
  const transport::KeyFolder keys{config.deployment().curve_keys()};
  if (sockets.curve->serves()) {
    const std::vector<std::string> allowed = keys.AllowedKeys();
    *zap = std::make_unique<transport::ZapAuthenticator>(context, allowed);
    RoleLogger(role)->info("CURVE: serving with {}, admitting the {} key(s) in {}",
                           keys.server_key().string(), allowed.size(), keys.allowed().string());
  }
  if (sockets.curve->connects()) {
    RoleLogger(role)->info("CURVE: connecting with {}", keys.client_key(role).string());
  }
  return sockets;
}

void LogTo(const RoleProcessOptions& options, const std::string& name) {
  AddLogFile((fs::path(options.out) / "logs" / (name + ".log")).string());
}

RoleStatus Identity(const std::string& role) {
  RoleStatus identity;
  identity.set_role(role);
  return identity;
}

// Appends named atomic counters to a status.
void AddCounters(
    RoleStatus* status,
    std::initializer_list<std::pair<const char*, const std::atomic<uint64_t>*>> counters) {
  for (const auto& [name, value] : counters) {
    Counter* counter = status->add_counters();
    counter->set_name(name);
    counter->set_value(value->load());
  }
}

// What a receiving role (learner, discriminator) counts at its trajectory socket: all that
// arrived, and what it dropped by kind; with CURVE (`auth` not null), the clients refused.
template <typename ServiceCounters>
void AddIntakeCounters(RoleStatus* status, const ServiceCounters& c,
                       const transport::ZapAuthenticator* auth) {
  AddCounters(status, {{"received", &c.received},
                       {"malformed", &c.malformed},
                       {"not_protobuf", &c.faults.not_protobuf},
                       {"other_version", &c.faults.other_version},
                       {"wrong_body", &c.faults.wrong_body},
                       {"multipart", &c.receive.multipart},
                       {"oversized", &c.receive.oversized},
                       {"rejected", &c.rejected}});
  if (auth != nullptr) AddCounters(status, {{"curve_refused", &auth->refused_counter()}});
}

// A worker role's process (actor, scorer) once its workers are built: starts them with the
// role's client sockets, keeps the heartbeat `identity` + `fill` (the counters of the first
// service) while they work, and stops them on `stop` or their own failure, then joins
// (rethrowing the failure, a lost peer).
template <typename Workers>
void RunWorkers(const TrainConfig& config, const RoleProcessOptions& options,
                const std::string& role, const std::string& name, const RoleEndpoints& endpoints,
                Workers& workers, const RoleStatus& identity,
                const std::function<Heartbeat::Fill(const Workers&)>& fill,
                const std::atomic<bool>& stop) {
  zmq::context_t context;
  std::atomic<bool> workers_stop{false};
  std::unique_ptr<transport::ZapAuthenticator> zap;  // stays null: a worker only connects
  workers.Start(context, SecuredSockets(config, role, context, &zap), endpoints, workers_stop, {});
  const Heartbeat heartbeat(options.out, name, identity, fill(workers));
  while (!stop.load() && !workers_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  workers_stop.store(true);
  workers.Join();
}

}  // namespace

TrainingSummary RunLearnerProcess(const TrainConfig& requested, const RoleProcessOptions& options,
                                  const std::atomic<bool>& stop) {
  const TrainConfig config = Checked(requested, options);
  const RoleEndpoints endpoints = ProcessEndpoints(config, options.out);
  RoleSecurity(config, "learner");  // key files checked before the folder is touched
  RunFolderSession session(options.out, config, options.resume, options.overwrite);
  LearnerStage learner(config, options.out, options.resume, options.log);
  session.ClearOldRun();
  LogTo(options, "learner");
  session.Commit(config);
  if (!learner.SayIfBudgetLearned(options.log)) {
    zmq::context_t context;
    std::unique_ptr<transport::ZapAuthenticator> zap;
    const transport::SocketOptions sockets = SecuredSockets(config, "learner", context, &zap);
    RoleLogger("learner")->info("pid {}: trajectories at {}, weights at {}{}", ::getpid(),
                                endpoints.learner_trajectories(), endpoints.weights,
                                endpoints.imitation ? " (scored by the discriminator)" : "");
    learner.Start(context, sockets, endpoints, stop, options.progress,
                  endpoints.imitation ? DiscriminatorStage::UnknownMetrics() : ExtraMetrics{}, {});
    const learner::LearnerServiceCounters& c = learner.counters();
    const transport::ZapAuthenticator* auth = zap.get();
    const Heartbeat heartbeat(options.out, "learner", Identity("learner"),
                              [&c, auth](RoleStatus* s) {
                                s->clear_counters();
                                AddIntakeCounters(s, c, auth);
                                AddCounters(s, {{"stale", &c.stale},
                                                {"lost", &c.lost},
                                                {"duplicates", &c.duplicates},
                                                {"reordered", &c.reordered},
                                                {"published", &c.published},
                                                {"subscribers", &c.subscribers},
                                                {"env_steps", &c.env_steps}});
                                s->set_policy_version(c.version.load());
                                s->set_success_rate(c.success_rate.load());
                              });
    learner.Join();
  }
  TrainingSummary summary;
  learner.Summarize(stop, &summary);
  return summary;
}

DiscriminatorProcessSummary RunDiscriminatorProcess(const TrainConfig& requested,
                                                    const RoleProcessOptions& options,
                                                    const std::atomic<bool>& stop) {
  const TrainConfig config = Checked(requested, options);
  if (config.demos().empty()) {
    throw InputError(
        "the config has no demos: there is nothing to discriminate (set demos, "
        "or run without a discriminator)");
  }
  const RoleEndpoints endpoints = ProcessEndpoints(config, options.out);
  // One discriminator per run folder: it writes the disc-*.pt checkpoints.
  const RunFolderLock lock(options.out, "discriminator.lock");
  LogTo(options, "discriminator");
  zmq::context_t context;
  std::unique_ptr<transport::ZapAuthenticator> zap;
  const transport::SocketOptions sockets = SecuredSockets(config, "discriminator", context, &zap);
  DiscriminatorStage stage(config, context, sockets, endpoints, fs::path(options.out),
                           options.resume, options.log, fs::path(options.out) / "discriminator");
  if (endpoints.scorers > 0) {
    RoleLogger("discriminator")
        ->info(
            "pid {}: {} expert demos from {}, method {}; trajectories at {}, training D only: "
            "episodes to {} scorers at {}, D's weights at {}",
            ::getpid(), stage.demos(), config.demos(), config.imitation_method(),
            endpoints.trajectories, endpoints.scorers, endpoints.scoring,
            endpoints.discriminator_weights);
  } else {
    RoleLogger("discriminator")
        ->info("pid {}: {} expert demos from {}, method {}; trajectories at {}, scored to {}",
               ::getpid(), stage.demos(), config.demos(), config.imitation_method(),
               endpoints.trajectories, endpoints.scored_trajectories);
  }
  stage.Start(stop, {});
  {
    const discriminator::DiscriminatorServiceCounters& c = stage.counters();
    const Heartbeat heartbeat(options.out, "discriminator", Identity("discriminator"),
                              [&c, auth = zap.get()](RoleStatus* s) {
                                s->clear_counters();
                                AddIntakeCounters(s, c, auth);
                                AddCounters(s, {{"scored", &c.scored},
                                                {"passed", &c.passed},
                                                {"forwarded", &c.forwarded},
                                                {"unsent", &c.unsent},
                                                {"published", &c.published},
                                                {"d_updates", &c.updates}});
                                s->set_policy_version(static_cast<int64_t>(c.updates.load()));
                              });
    stage.Join();
  }
  const discriminator::DiscriminatorServiceCounters& c = stage.counters();
  DiscriminatorProcessSummary s;
  s.received = c.received.load();
  s.malformed = c.malformed.load();
  s.rejected = c.rejected.load();
  s.scored = c.scored.load();
  s.passed = c.passed.load();
  s.forwarded = c.forwarded.load();
  s.unsent = c.unsent.load();
  s.updates = c.updates.load();
  return s;
}

ScorerProcessSummary RunScorerProcess(const TrainConfig& requested,
                                      const RoleProcessOptions& options,
                                      const std::atomic<bool>& stop) {
  const TrainConfig config = Checked(requested, options);
  if (config.discriminator_scorers() < 1) {
    throw InputError(
        "the config has discriminator_scorers = 0: its discriminator scores itself (set "
        "discriminator_scorers, --scorers, to the number of scorers)");
  }
  if (options.scorer_id < 0 || options.scorer_id >= kMaxScorers * 1000) {
    throw InputError("scorer id " + std::to_string(options.scorer_id) +
                     " is invalid; accepted: 0 to " + std::to_string(kMaxScorers * 1000 - 1));
  }
  const RoleEndpoints endpoints = ProcessEndpoints(config, options.out);
  const std::string name = "scorer-" + std::to_string(options.scorer_id);
  LogTo(options, name);
  ScorerPool pool(config, options.scorer_id, 1);
  RoleLogger("scorer")->info(
      "scorer {}, pid {}: episodes from {}, D's weights from {}, scored to {}", options.scorer_id,
      ::getpid(), endpoints.scoring, endpoints.discriminator_weights,
      endpoints.scored_trajectories);
  RoleStatus identity = Identity("scorer");
  identity.set_actor_id(options.scorer_id);
  RunWorkers<ScorerPool>(
      config, options, "scorer", name, endpoints, pool, identity,
      [](const ScorerPool& p) -> Heartbeat::Fill {
        const discriminator::ScorerServiceCounters& c = p.services().front()->counters();
        return [&c](RoleStatus* s) {
          s->clear_counters();
          AddIntakeCounters(s, c, nullptr);
          AddCounters(s, {{"scored", &c.scored},
                          {"passed", &c.passed},
                          {"forwarded", &c.forwarded},
                          {"unsent", &c.unsent},
                          {"weights_applied", &c.weights_applied},
                          {"weights_ignored", &c.weights_ignored},
                          {"weights_malformed", &c.weights_malformed},
                          {"scored_late", &c.scored_late}});
          s->set_policy_version(c.d_version.load());
        };
      },
      stop);
  const discriminator::ScorerServiceCounters& c = pool.services().front()->counters();
  ScorerProcessSummary s;
  s.received = c.received.load();
  s.malformed = c.malformed.load();
  s.rejected = c.rejected.load();
  s.scored = c.scored.load();
  s.passed = c.passed.load();
  s.forwarded = c.forwarded.load();
  s.unsent = c.unsent.load();
  s.weights_applied = c.weights_applied.load();
  s.d_version = c.d_version.load();
  return s;
}

ActorProcessSummary RunActorProcess(const TrainConfig& requested, const RoleProcessOptions& options,
                                    const std::atomic<bool>& stop) {
  const TrainConfig config = Checked(requested, options);
  if (options.actor_id < 0 || options.actor_id > 1000000) {
    throw InputError("actor id " + std::to_string(options.actor_id) +
                     " is invalid; accepted: 0 to 1000000");
  }
  const RoleEndpoints endpoints = ProcessEndpoints(config, options.out);
  LogTo(options, "actor-" + std::to_string(options.actor_id));
  // Every incarnation draws fresh episodes: a restarted actor must not replay its last life.
  std::random_device entropy;
  const uint64_t salt = (uint64_t{entropy()} << 32) ^ entropy();
  ActorFleet fleet(config, salt, options.actor_id, 1);
  RoleLogger("actor")->info("actor {}, pid {}: trajectories to {}, weights from {}",
                            options.actor_id, ::getpid(), endpoints.trajectories,
                            endpoints.weights);
  RoleStatus identity = Identity("actor");
  identity.set_actor_id(options.actor_id);
  identity.set_incarnation(fleet.actors().front()->incarnation());
  RunWorkers<ActorFleet>(
      config, options, "actor", "actor-" + std::to_string(options.actor_id), endpoints, fleet,
      identity,
      [](const ActorFleet& f) -> Heartbeat::Fill {
        const actor::ActorServiceCounters& c = f.services().front()->counters();
        return [&c](RoleStatus* s) {
          s->clear_counters();
          AddCounters(s, {{"episodes_sent", &c.episodes_sent},
                          {"send_retries", &c.send_retries},
                          {"paced", &c.paced},
                          {"updates_applied", &c.updates_applied},
                          {"updates_ignored", &c.updates_ignored},
                          {"updates_malformed", &c.updates_malformed},
                          {"unconfirmed", &c.unconfirmed},
                          {"env_steps", &c.env_steps}});
          s->set_policy_version(c.policy_version.load());
        };
      },
      stop);
  const actor::ActorServiceCounters& c = fleet.services().front()->counters();
  ActorProcessSummary s;
  s.episodes_sent = c.episodes_sent.load();
  s.env_steps = c.env_steps.load();
  s.updates_applied = c.updates_applied.load();
  s.updates_malformed = c.updates_malformed.load();
  s.send_retries = c.send_retries.load();
  s.unconfirmed = c.unconfirmed.load();
  return s;
}

}  // namespace rilo::runner
