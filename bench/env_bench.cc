// Grid world speed: random-policy stepping with resets, map generation, observation encoding
// and the planner's search. items_per_second is steps (or maps) per second, one thread.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "env/grid_world.h"
#include "env/map_generator.h"
#include "env/planner.h"

namespace rilo::bench {
namespace {

using env::GridConfig;
using env::GridKind;
using env::MoveStyle;

GridConfig Config(GridKind kind, MoveStyle moves) {
  GridConfig c;
  c.kind = kind;
  c.moves = moves;
  return env::ValidateGridConfig(c);
}

// What an actor does per step: write the observation, pick an action, step, reset when done
// (every reset draws and checks a new map).
void RandomPolicyStep(benchmark::State& state, GridKind kind, MoveStyle moves) {
  env::GridWorld world(Config(kind, moves), 1);
  std::vector<float> map(world.observation_spec().map_floats());
  float features[2];
  Rng rng(2);
  const auto n = static_cast<uint32_t>(world.num_actions());
  world.Reset();
  int64_t episodes = 0;
  for (auto _ : state) {
    world.WriteObservation(map.data(), features);
    benchmark::DoNotOptimize(map.data());
    if (world.Step(static_cast<int>(rng.Uniform(n))).done()) {
      world.Reset();
      ++episodes;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_episode"] =
      static_cast<double>(state.iterations()) / static_cast<double>(std::max<int64_t>(episodes, 1));
}

void MapGeneration(benchmark::State& state, GridKind kind, MoveStyle moves) {
  env::MapGenerator generator(Config(kind, moves));
  Rng rng(3);
  env::GridMap map;
  for (auto _ : state) {
    generator.Generate(rng, &map);
    benchmark::DoNotOptimize(map);
  }
  state.SetItemsProcessed(state.iterations());
}

void ObservationEncoding(benchmark::State& state, GridKind kind) {
  env::GridWorld world(Config(kind, MoveStyle::kFourWay), 4);
  world.Reset();
  std::vector<float> map(world.observation_spec().map_floats());
  float features[2];
  for (auto _ : state) {
    world.WriteObservation(map.data(), features);
    benchmark::DoNotOptimize(map.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void PlannerDistances(benchmark::State& state, GridKind kind, MoveStyle moves) {
  env::MapGenerator generator(Config(kind, moves));
  const env::MoveRules rules = env::MoveRulesOf(ValidateGridConfig(Config(kind, moves)));
  Rng rng(5);
  std::vector<env::GridMap> maps(256);
  for (auto& m : maps) generator.Generate(rng, &m);
  env::DistanceField field;
  size_t i = 0;
  for (auto _ : state) {
    env::ComputeDistances(maps[i++ & 255], rules, &field);
    benchmark::DoNotOptimize(field);
  }
  state.SetItemsProcessed(state.iterations());
}

const bool kRegistered = [] {
  for (GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    const std::string env(env::GridKindName(kind));
    for (MoveStyle moves :
         {MoveStyle::kFourWay, MoveStyle::kKing, MoveStyle::kKnight, MoveStyle::kSixteenWay}) {
      const std::string suffix = env + "/" + std::string(env::MoveStyleName(moves));
      benchmark::RegisterBenchmark(("BM_RandomPolicyStep/" + suffix).c_str(), RandomPolicyStep,
                                   kind, moves);
      benchmark::RegisterBenchmark(("BM_MapGeneration/" + suffix).c_str(), MapGeneration, kind,
                                   moves);
      benchmark::RegisterBenchmark(("BM_PlannerDistances/" + suffix).c_str(), PlannerDistances,
                                   kind, moves);
    }
    benchmark::RegisterBenchmark(("BM_ObservationEncoding/" + env).c_str(), ObservationEncoding,
                                 kind);
  }
  return true;
}();

}  // namespace
}  // namespace rilo::bench
