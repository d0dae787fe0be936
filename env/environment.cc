#include "env/environment.h"

#include <string>

#include "common/check.h"
#include "common/error.h"

namespace rilo::env {

const char* OutcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kRunning:
      return "running";
    case Outcome::kGoal:
      return "goal";
    case Outcome::kTrap:
      return "trap";
    case Outcome::kTimeout:
      return "timeout";
  }
  return "?";
}

std::string_view RewardKindName(RewardKind kind) {
  return kind == RewardKind::kSparse ? "sparse" : "dense";
}

RewardKind ParseRewardKind(std::string_view name) {
  if (name == "sparse") return RewardKind::kSparse;
  if (name == "dense") return RewardKind::kDense;
  throw InputError("unknown reward '" + std::string(name) + "'; accepted: sparse, dense");
}

Environment::Environment(ObservationSpec spec, int num_actions, int max_actions,
                         float timeout_reward)
    : spec_(spec),
      num_actions_(num_actions),
      max_actions_(max_actions),
      timeout_reward_(timeout_reward) {
  RILO_CHECK_GT(num_actions_, 0);
  RILO_CHECK_GT(max_actions_, 0);
}

void Environment::Reset() {
  DoReset(rng_);
  BeginEpisode();
}

void Environment::BeginEpisode() {
  steps_ = 0;
  done_ = false;
  ++episodes_;
}

StepResult Environment::Step(int action) {
  RILO_CHECK(!done_) << "Step on a finished episode; call Reset first";
  RILO_CHECK(action >= 0 && action < num_actions_)
      << "action " << action << " outside [0, " << num_actions_ << ")";
  ++steps_;
  StepResult result;
  if (steps_ > max_actions_) {
    // The action beyond the limit is not carried out: it ends the episode (paper app. A).
    result = StepResult{timeout_reward_, Outcome::kTimeout};
  } else {
    result = DoStep(action);
  }
  done_ = result.done();
  return result;
}

}  // namespace rilo::env
