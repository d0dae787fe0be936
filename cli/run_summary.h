// The lines rilo train and rilo learner print when a run ends: steps, updates and v, then the
// learner's message counters. Scripts read them (bench/launch_scaling.sh). Thread safety:
// main's thread only.
#ifndef RILO_CLI_RUN_SUMMARY_H_
#define RILO_CLI_RUN_SUMMARY_H_

#include <string>

#include "runner/training_run.h"

namespace rilo::cli {

// "<prefix>done after N env steps, U updates; v V" (or "stopped"), then "messages: ...".
void PrintLearnerSummary(const runner::TrainingSummary& s, const std::string& prefix);

}  // namespace rilo::cli

#endif  // RILO_CLI_RUN_SUMMARY_H_
