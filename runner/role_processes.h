// One role of a training run as a process of its own (rilo learner, rilo discriminator,
// rilo scorer, rilo actor; deploy/launch.sh starts them): the same stages as the embedded run
// (learner_stage.h, discriminator_stage.h, actor_fleet.h), joined over the deployment's
// ipc:// or tcp:// endpoints (deployment.h) instead of inproc://. The learner owns the run
// folder (run_folder.h); the discriminator writes only its own checkpoints there, under a lock
// of its own; actors keep nothing. Each process logs to stderr and <out>/logs/ROLE.log.
// Thread safety: each Run* blocks its caller; `stop` may be set from a signal handler.
#ifndef RILO_RUNNER_ROLE_PROCESSES_H_
#define RILO_RUNNER_ROLE_PROCESSES_H_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include "rilo/train_config.pb.h"
#include "runner/training_run.h"

namespace rilo::runner {

struct RoleProcessOptions {
  std::string out;         // the run folder the roles share
  bool resume = false;     // learner, discriminator: continue from the folder's checkpoints
  bool overwrite = false;  // learner: start over in a folder that holds a run (--force)
  bool progress = true;    // learner: a progress line on stderr
  std::FILE* log = stdout;
  int actor_id = 0;   // actor: its stable id (the incarnation changes with every start)
  int scorer_id = 0;  // scorer: its id
};

// The learner: binds its trajectory endpoint and the weights; trains to the budget.
TrainingSummary RunLearnerProcess(const TrainConfig& config, const RoleProcessOptions& options,
                                  const std::atomic<bool>& stop);

struct DiscriminatorProcessSummary {
  uint64_t received = 0, malformed = 0, rejected = 0, scored = 0, passed = 0, forwarded = 0,
           unsent = 0, updates = 0;
};

// The discriminator (config.demos must be set): binds the actors' trajectory endpoint and
// pushes scored episodes to the learner's.
DiscriminatorProcessSummary RunDiscriminatorProcess(const TrainConfig& config,
                                                    const RoleProcessOptions& options,
                                                    const std::atomic<bool>& stop);

struct ScorerProcessSummary {
  uint64_t received = 0, malformed = 0, rejected = 0, scored = 0, passed = 0, forwarded = 0,
           unsent = 0, weights_applied = 0;
  int64_t d_version = -1;
};

// One scorer (config.discriminator_scorers > 0): takes episodes and D's weights from the
// discriminator's scoring endpoints and pushes scored episodes to the learner's.
ScorerProcessSummary RunScorerProcess(const TrainConfig& config, const RoleProcessOptions& options,
                                      const std::atomic<bool>& stop);

struct ActorProcessSummary {
  uint64_t episodes_sent = 0, env_steps = 0, updates_applied = 0, updates_malformed = 0,
           send_retries = 0;
  uint64_t unconfirmed = 0;  // sent, not in the learner's receipts at exit
};

// One actor: connects to the trajectory endpoint and the weights and acts until stopped.
ActorProcessSummary RunActorProcess(const TrainConfig& config, const RoleProcessOptions& options,
                                    const std::atomic<bool>& stop);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_ROLE_PROCESSES_H_
