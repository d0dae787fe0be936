// Linear schedules of training settings over the environment steps learned from (the
// learning rate and the entropy bonus anneal this way; rl-findings.md: constant settings
// made greedy success swing by up to 20 points). Thread safety: pure.
#ifndef RILO_LEARNER_SCHEDULE_H_
#define RILO_LEARNER_SCHEDULE_H_

#include <cstdint>

namespace rilo::learner {

// `start` at step 0, moving linearly to `end` at `steps`, `end` after; `start` when steps = 0.
inline double LinearSchedule(double start, double end, uint64_t steps, uint64_t at) {
  if (steps == 0) return start;
  if (at >= steps) return end;
  return start + (end - start) * (static_cast<double>(at) / static_cast<double>(steps));
}

}  // namespace rilo::learner

#endif  // RILO_LEARNER_SCHEDULE_H_
