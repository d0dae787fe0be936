#include "env/grid_observation_codec.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "env/grid_world.h"

namespace rilo::env {
namespace {

// The layout as a log keeps it: one byte per cell, 0 empty, 1 trap or wall, 2 goal.
std::string CellsOf(const GridMap& map) {
  std::string cells(static_cast<size_t>(map.width * map.height), '\0');
  for (int c = 0; c < map.width * map.height; ++c) {
    cells[static_cast<size_t>(c)] = map.IsTrap(c) ? 1 : c == map.goal ? 2 : 0;
  }
  return cells;
}

// The codec rebuilds, from a layout and agent cells, the bytes the world gave at each state,
// and puts tau after the world's features.
TEST(GridObservationCodecTest, RebuildsTheWorldsObservations) {
  for (const GridKind kind : {GridKind::kFull, GridKind::kPartial}) {
    GridConfig config;
    config.kind = kind;
    config.moves = MoveStyle::kKing;
    config = ValidateGridConfig(config);
    GridWorld world(config, 3);
    GridObservationCodec codec(config);
    ASSERT_EQ(codec.spec().map_floats(), world.observation_spec().map_floats());
    ASSERT_EQ(codec.num_features(), 3);
    ASSERT_EQ(codec.tau_feature(), 2);
    Rng rng(4);
    for (int episode = 0; episode < 50; ++episode) {
      world.Reset();
      const std::string cells = CellsOf(world.map());
      std::vector<int32_t> positions;
      std::vector<std::vector<float>> seen;
      for (bool done = false;;) {
        positions.push_back(world.agent());
        seen.emplace_back(world.observation_spec().map_floats() + 2);
        world.WriteObservation(seen.back().data(), seen.back().data() + seen.back().size() - 2);
        if (done) break;
        done = world.Step(static_cast<int>(rng.Uniform(8))).done();
      }
      ASSERT_EQ(codec.Begin({config.size, config.size, cells, positions, {}}),
                static_cast<int>(positions.size()));
      std::vector<float> got(codec.spec().map_floats() + 3);
      for (size_t s = 0; s < seen.size(); ++s) {
        const bool tau = s % 2 == 1;
        codec.WriteWithTau(static_cast<int>(s), tau, got.data(), got.data() + got.size() - 3);
        ASSERT_EQ(std::vector<float>(got.begin(), got.end() - 1), seen[s]) << "state " << s;
        ASSERT_EQ(got.back(), tau ? 1.0f : 0.0f);
      }
    }
  }
}

TEST(GridObservationCodecTest, BadRecordsAreRefusedByName) {
  GridConfig config = ValidateGridConfig(GridConfig{});
  GridObservationCodec codec(config);
  std::string cells(169, '\0');
  cells[84] = 2;  // the goal
  const std::vector<int32_t> inside = {0, 12};
  const std::vector<int32_t> outside = {0, 169};
  const std::vector<float> poses = {1, 2, 3};
  const auto message = [&](const StateRecord& states) {
    try {
      codec.Begin(states);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({7, 7, cells, inside, {}}),
            "trajectory layout 7x7 does not fit the grid's 13x13");
  EXPECT_EQ(message({13, 13, cells, outside, {}}),
            "trajectory state 1 is at cell 169, outside the grid");
  EXPECT_EQ(message({13, 13, cells, {}, {}}), "a grid trajectory without states");
  EXPECT_EQ(message({13, 13, cells, inside, poses}), "a grid trajectory carries doom-myway poses");
  EXPECT_NE(message({13, 13, std::string(168, '\0'), inside, {}}), "accepted");  // DecodeCells
}

}  // namespace
}  // namespace rilo::env
