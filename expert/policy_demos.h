// Demonstrations from a trained policy (the paper's experts: agents trained on the dense
// reward), recorded like the planner's: states only, no actions. The policy acts greedily
// (its most probable action, no exploration) in the environment it was trained in, or for
// doom-myway from another spawn (DemoRecording::policy_spawn).
// Thread safety: one call per thread.
#ifndef RILO_EXPERT_POLICY_DEMOS_H_
#define RILO_EXPERT_POLICY_DEMOS_H_

#include <functional>
#include <string>

#include "expert/demo_recorder.h"

namespace rilo::expert {

// `recording.env` is ignored: the environment comes from the policy snapshot at
// `policy_path` (a run folder or a policy.pb). Throws InputError / IoError, and InputError
// for a `policy_spawn` given with a grid policy.
DemoSummary RecordPolicyDemos(const std::string& policy_path, const DemoRecording& recording,
                              const std::function<void(uint64_t)>& progress = {});

}  // namespace rilo::expert

#endif  // RILO_EXPERT_POLICY_DEMOS_H_
