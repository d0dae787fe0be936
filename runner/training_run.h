// A training run in one process: the learner service and N actor services as threads over
// inproc:// ZeroMQ (the same components the distributed deployment starts as processes), with
// a run folder holding
//   config.pbtxt            the effective TrainConfig (rewritten only once a resume has loaded
//                           its checkpoint)
//   metrics.csv             one row per update
//   events.out.tfevents.*   the same rows for TensorBoard, one file per session of the run
//   checkpoints/ckpt-V.pt   learner checkpoints (policy, Adam, version, v, counters), framed
//                           with checksums and written atomically every checkpoint_every
//                           updates and at the end; the last keep_checkpoints are kept
//   checkpoints/disc-N.pt   the discriminator's, when the run imitates
//   policy.pb               the latest weights as a PolicySnapshot (for eval and demos)
//   run.lock                held (flock) by the run that writes the folder
// The folder's rules (one writer, no silent overwrite, what a resume may change) are in
// run_folder.h. Resuming restores the newest checkpoint that loads (a damaged one falls back
// to the one before, with a warning); the learner continues bit-exactly from it, and the
// actors start fresh environments seeded from (seed, version). Rows and events past the
// restored version (written after the last checkpoint of a killed run) are dropped.
// Thread safety: RunTraining blocks its caller; `stop` may be set from any thread or a
// signal handler.
#ifndef RILO_RUNNER_TRAINING_RUN_H_
#define RILO_RUNNER_TRAINING_RUN_H_

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include "rilo/train_config.pb.h"
#include "runner/run_folder.h"  // StoredTrainConfig

namespace rilo::runner {

struct TrainingRunOptions {
  std::string out;         // the run folder
  bool resume = false;     // continue the run in `out`
  bool overwrite = false;  // start over in a folder that holds a run
  bool progress = true;    // progress line on stderr
  std::FILE* log = stdout;
};

struct TrainingSummary {
  uint64_t env_steps = 0;
  int64_t version = 0;
  double success_rate = 0;   // v
  bool stopped = false;      // by `stop`, before the budget
  std::string resumed_from;  // the checkpoint a resumed run started from
  uint64_t received = 0, malformed = 0, rejected = 0, stale = 0, lost = 0, duplicates = 0,
           reordered = 0;
  uint64_t published = 0;
  // The discriminator's counters, when the run imitates (config.demos set).
  bool discriminator = false;
  uint64_t scored = 0, passed = 0, discriminator_malformed = 0, discriminator_rejected = 0,
           discriminator_updates = 0;
};

// Runs until the env-step budget is learned from or `stop` is set. Throws InputError /
// IoError for a bad config or folder.
TrainingSummary RunTraining(const TrainConfig& config, const TrainingRunOptions& options,
                            const std::atomic<bool>& stop);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_TRAINING_RUN_H_
