// Which finished episodes of a batch of environments to count when a fixed number is wanted.
// Taking the first ones to finish favours short episodes: a success that ends early lets its
// environment finish a second one before another's timeout ends its first, so a rate taken
// that way is biased towards whatever ends episodes early (with 64 environments and 100
// episodes of doom-myway, most of the second round). Counting, in each environment, its
// first `wanted / n` episodes (one more in the first `wanted % n`) is not: an environment's
// episodes follow one another, and how many of them count is fixed before any is played.
// Thread safety: a value type, used by one thread.
#ifndef RILO_ACTOR_EPISODE_QUOTA_H_
#define RILO_ACTOR_EPISODE_QUOTA_H_

#include <cstdint>
#include <vector>

#include "common/check.h"

namespace rilo::actor {

class EpisodeQuota {
 public:
  EpisodeQuota(uint64_t wanted, int num_envs) : left_(static_cast<size_t>(num_envs)) {
    RILO_CHECK_GT(num_envs, 0);
    const auto n = static_cast<uint64_t>(num_envs);
    for (size_t i = 0; i < left_.size(); ++i) left_[i] = wanted / n + (i < wanted % n ? 1 : 0);
    remaining_ = wanted;
  }

  // Whether the episode environment `env` just finished counts; it is counted if so.
  bool Take(int env) {
    uint64_t& left = left_.at(static_cast<size_t>(env));
    if (left == 0) return false;
    --left;
    --remaining_;
    return true;
  }
  bool done() const { return remaining_ == 0; }

 private:
  std::vector<uint64_t> left_;
  uint64_t remaining_ = 0;
};

}  // namespace rilo::actor

#endif  // RILO_ACTOR_EPISODE_QUOTA_H_
