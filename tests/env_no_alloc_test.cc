// Stepping, resetting and observing allocate nothing: this binary counts every operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "env/grid_world.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// The replacement pair below is malloc/free on both sides, which GCC cannot see across
// the two functions.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace rilo::env {
namespace {

TEST(EnvNoAllocTest, StepsResetsAndObservationsAllocateNothing) {
  for (GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    for (MoveStyle moves :
         {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight, MoveStyle::kSixteenWay}) {
      for (RewardKind reward : {RewardKind::kSparse, RewardKind::kDense}) {
        GridConfig config;
        config.kind = kind;
        config.moves = moves;
        config.reward = reward;
        GridWorld world(config, 1);
        std::vector<float> map(world.observation_spec().map_floats());
        float features[2];
        Rng rng(2);
        world.Reset();
        const long before = g_allocations.load();
        for (int i = 0; i < 20000; ++i) {
          world.WriteObservation(map.data(), features);
          if (world.Step(static_cast<int>(rng.Uniform(static_cast<uint32_t>(world.num_actions()))))
                  .done()) {
            world.Reset();
          }
        }
        EXPECT_EQ(g_allocations.load() - before, 0)
            << GridKindName(kind) << " " << MoveStyleName(moves) << " " << RewardKindName(reward);
      }
    }
  }
}

}  // namespace
}  // namespace rilo::env
