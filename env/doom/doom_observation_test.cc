#include "env/doom/doom_observation.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "env/doom/doom_world.h"

namespace rilo::env::doom {
namespace {

StateRecord Poses(std::span<const float> poses) {
  StateRecord states;
  states.poses = poses;
  return states;
}

// Random episodes: the codec rebuilds, from the float poses a log would keep, exactly the
// observation the world gave at each state, for RGB and grey and stacks of 1 and 3.
TEST(DoomObservationTest, RebuildsTheWorldsObservationsFromPoses) {
  for (const bool grey : {false, true}) {
    for (const int stack : {1, 3}) {
      DoomConfig config;
      config.spawn = SpawnRule::kDense;
      config.actions = ActionSpace::kMulti;
      config.grey = grey;
      config.frame_stack = stack;
      config.timeout_tics = 400;
      DoomWorld world(config, 7);
      DoomObservationCodec codec(config);
      ASSERT_EQ(codec.spec().map_floats(), world.observation_spec().map_floats());
      EXPECT_EQ(codec.num_features(), 1);
      EXPECT_EQ(codec.tau_feature(), 0);
      Rng rng(8);
      for (int episode = 0; episode < 3; ++episode) {
        world.Reset();
        std::vector<float> poses;
        std::vector<std::vector<float>> seen;
        for (bool done = false;;) {
          const Pose p = world.pose();
          poses.insert(poses.end(),
                       {static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                        static_cast<float>(p.angle)});
          seen.emplace_back(world.observation_spec().map_floats());
          world.WriteObservation(seen.back().data(), nullptr);
          if (done) break;
          done = world.Step(static_cast<int>(rng.Uniform(8))).done();
        }
        ASSERT_EQ(codec.Begin(Poses(poses)), static_cast<int>(seen.size()));
        std::vector<float> map(codec.spec().map_floats());
        float tau = -1.0f;
        for (size_t s = 0; s < seen.size(); ++s) {
          codec.WriteWithTau(static_cast<int>(s), true, map.data(), &tau);
          ASSERT_EQ(map, seen[s]) << "grey " << grey << ", stack " << stack << ", state " << s;
          ASSERT_EQ(tau, 1.0f);
        }
        // Out of order, too: the frame cache must not hand back another state's frame.
        codec.Write(0, map.data(), nullptr);
        ASSERT_EQ(map, seen[0]);
        codec.Write(static_cast<int>(seen.size()) - 1, map.data(), nullptr);
        ASSERT_EQ(map, seen.back());
      }
    }
  }
}

TEST(DoomObservationTest, BadPosesAreRefusedByName) {
  DoomObservationCodec codec(DoomConfig{});
  const auto message = [&](const StateRecord& states) {
    try {
      codec.Begin(states);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::vector<float> two = {240, -176};
  EXPECT_EQ(message(Poses(two)),
            "doom-myway poses: 2 values; expected 3 (x, y, angle) per state, at least one state");
  const std::vector<float> wall = {240, -176, 0, 161, -176, 0};
  EXPECT_NE(message(Poses(wall)).find("doom-myway pose 1 (161.000000"), std::string::npos);
  const std::vector<float> nan = {240, -176, std::nanf("")};
  EXPECT_NE(message(Poses(nan)).find("is not a place the player fits"), std::string::npos);
  const std::vector<int32_t> cells = {3};
  StateRecord grid;
  grid.positions = cells;
  EXPECT_EQ(message(grid), "a doom-myway trajectory carries a grid layout or cells");
  EXPECT_EQ(message({}),
            "doom-myway poses: 0 values; expected 3 (x, y, angle) per state, at least one state");
}

}  // namespace
}  // namespace rilo::env::doom
