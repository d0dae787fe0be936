// The actor and the learner, wired directly (no transport), learn a small task: a 4-way agent
// on an open 7x7 grid-f (border traps only) with the dense reward. Seeded; the deadline is a
// count of updates, not time.
#include <gtest/gtest.h>

#include <cstdio>
#include <deque>
#include <numeric>
#include <string>

#include <torch/torch.h>

#include "actor/actor.h"
#include "learner/learner.h"
#include "model/compute_threads.h"

namespace rilo {
namespace {

// The learner's compute threads (one, and the two-shard update that training uses on two
// cores) and the encoder's precision (bf16 convolutions where the CPU has them).
struct LearningCase {
  int threads;
  bool bf16;
};

class A2CLearningTest : public ::testing::TestWithParam<LearningCase> {};

TEST_P(A2CLearningTest, FourWayOnAnOpenGridReachesHighSuccess) {
  if (GetParam().bf16 && !model::CpuHasBf16Compute()) {
    GTEST_SKIP() << "this CPU has no bf16 arithmetic";
  }
  // One intra-op thread: reductions in a fixed order, so the run is the same every time.
  model::UseOneComputeThread();
  env::GridConfig grid;
  grid.kind = env::GridKind::kFull;
  grid.size = 7;
  grid.trap_probability = 0.0;
  grid.moves = env::MoveStyle::kFourWay;
  grid.reward = env::RewardKind::kDense;

  model::PolicyNetworkConfig sizes;
  sizes.channels = 8;
  sizes.norm_groups = 4;
  sizes.hidden = 64;
  sizes.precision = GetParam().bf16 ? model::Precision::kBFloat16 : model::Precision::kFloat32;
  const model::PolicyNetworkConfig network = actor::NetworkConfigFor(grid, sizes);

  actor::ActorConfig actor_config;
  actor_config.env = grid;
  actor_config.num_envs = 32;
  actor_config.seed = 5;
  actor::Actor actor(actor_config, network);
  learner::LearnerConfig learner_config;
  learner_config.learning_rate = 1e-3;
  learner_config.compute_threads = GetParam().threads;
  learner::Learner learner(grid, network, learner_config, 5);

  PolicyUpdate update;
  learner.MakePolicyUpdate(&update);
  std::vector<TrajectoryMessage> finished;
  std::deque<double> recent;
  double best = 0;
  for (int update_count = 0; update_count < 400; ++update_count) {
    while (finished.size() < 64) actor.Step(&finished);
    const learner::UpdateMetrics m = learner.Update(finished);
    finished.clear();
    recent.push_back(m.success);
    if (recent.size() > 10) recent.pop_front();
    const double mean =
        std::accumulate(recent.begin(), recent.end(), 0.0) / static_cast<double>(recent.size());
    best = std::max(best, recent.size() == 10 ? mean : 0.0);
    learner.MakePolicyUpdate(&update);
    ASSERT_TRUE(actor.ApplyUpdate(update));
    if (update_count % 50 == 0) {
      std::printf("update %d: success %.2f (mean of 10 %.2f), entropy %.2f, lag %.2f\n",
                  update_count, m.success, mean, m.entropy, m.policy_lag);
    }
    if (best > 0.85) break;
  }
  // A random policy gets about 0.2 here; with epsilon 0.05 the best sampled policy gets about
  // 0.9, so 0.85 is a clear sign of learning without sitting on the plateau's edge.
  EXPECT_GT(best, 0.85);
  // The actor never goes back to an older version.
  PolicyUpdate old = update;
  old.set_version(update.version() - 1);
  EXPECT_FALSE(actor.ApplyUpdate(old));
}

INSTANTIATE_TEST_SUITE_P(Compute, A2CLearningTest,
                         ::testing::Values(LearningCase{1, false}, LearningCase{2, false},
                                           LearningCase{2, true}),
                         [](const ::testing::TestParamInfo<LearningCase>& p) {
                           return std::to_string(p.param.threads) + "Threads" +
                                  (p.param.bf16 ? "Bf16" : "");
                         });

}  // namespace
}  // namespace rilo
