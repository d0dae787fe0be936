// doom-myway speed: frames drawn per second at the picture and observation sizes, physics
// tics, and random-policy stepping as an actor does it (render, observation, step, reset).
// items_per_second is frames, tics or steps per second, one thread.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/rng.h"
#include "env/doom/distance_field.h"
#include "env/doom/doom_world.h"
#include "env/doom/renderer.h"

namespace rilo::bench {
namespace {

namespace doom = env::doom;

// Poses spread over the whole level, facing anywhere: views of rooms, corridors and doorways.
std::vector<doom::Pose> SpreadPoses(size_t n) {
  const doom::Level& level = doom::MyWayHome();
  const doom::DistanceField& field = doom::MyWayHomeDistances();
  Rng rng(11);
  std::vector<doom::Pose> poses;
  while (poses.size() < n) {
    const doom::Pose pose{
        level.min + (level.max - level.min)
                        .cwiseProduct(Eigen::Vector2d(rng.UniformDouble(), rng.UniformDouble())),
        360.0 * rng.UniformDouble()};
    if (!level.BoxHitsWall(pose.position) && std::isfinite(field.At(pose.position)))
      poses.push_back(pose);
  }
  return poses;
}

void Render(benchmark::State& state, int width, int height) {
  doom::Renderer renderer(doom::MyWayHome(), width, height);
  const std::vector<doom::Pose> poses = SpreadPoses(1024);
  std::vector<uint8_t> frame(static_cast<size_t>(width) * height * 3);
  size_t i = 0;
  for (auto _ : state) {
    renderer.Render(poses[i++ & 1023], frame.data());
    benchmark::DoNotOptimize(frame.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void Tics(benchmark::State& state) {
  const doom::Level& level = doom::MyWayHome();
  Rng rng(12);
  doom::PlayerState player;
  player.position = level.SpawnOf(10).position;
  doom::Buttons buttons{true, false, false};
  int64_t n = 0;
  for (auto _ : state) {
    if ((n & 31) == 0) buttons = doom::ActionButtons(doom::ActionSpace::kMulti)[rng.Uniform(8)];
    benchmark::DoNotOptimize(doom::Tic(level, buttons, player));
    if ((++n & 4095) == 0) player = doom::PlayerState{level.SpawnOf(10).position};
  }
  state.SetItemsProcessed(state.iterations());
}

void RandomPolicyStep(benchmark::State& state, doom::ActionSpace actions) {
  doom::DoomConfig config;
  config.actions = actions;
  config.spawn = doom::SpawnRule::kDense;
  doom::DoomWorld world(config, 1);
  std::vector<float> map(world.observation_spec().map_floats());
  Rng rng(2);
  const auto n = static_cast<uint32_t>(world.num_actions());
  world.Reset();
  for (auto _ : state) {
    world.WriteObservation(map.data(), nullptr);
    benchmark::DoNotOptimize(map.data());
    if (world.Step(static_cast<int>(rng.Uniform(n))).done()) world.Reset();
  }
  state.SetItemsProcessed(state.iterations());
}

const bool kRegistered = [] {
  benchmark::RegisterBenchmark("BM_DoomRender/160x120", Render, 160, 120);
  benchmark::RegisterBenchmark("BM_DoomRender/42x42", Render, 42, 42);
  benchmark::RegisterBenchmark("BM_DoomTic", Tics);
  for (doom::ActionSpace actions : {doom::ActionSpace::kSingle, doom::ActionSpace::kMulti}) {
    benchmark::RegisterBenchmark(
        ("BM_DoomRandomPolicyStep/" + std::string(doom::ActionSpaceName(actions))).c_str(),
        RandomPolicyStep, actions);
  }
  return true;
}();

}  // namespace
}  // namespace rilo::bench
