#include "env/registry/env_config.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "env/grid_world.h"

namespace rilo::env {
namespace {

TEST(EnvConfigTest, NamesAndShapesOfEachKind) {
  const EnvConfig grid = ValidateEnvConfig(GridConfig{});
  ASSERT_NE(GridOf(grid), nullptr);
  EXPECT_EQ(DoomOf(grid), nullptr);
  EXPECT_EQ(EnvName(grid), "grid-f");
  EXPECT_EQ(MovesName(grid), "4-way");
  EXPECT_EQ(EnvDescription(grid), "grid-f, 4-way moves, 13x13");
  EXPECT_EQ(MaxActionsOf(grid), 25);  // the paper's grid-f limit, resolved from 0
  EXPECT_EQ(NumActionsOf(grid), 4);
  const ObservationSpec g = ObservationSpecOf(grid);
  EXPECT_EQ(g.channels * g.height * g.width, 13 * 13);
  EXPECT_EQ(g.num_features, 2);

  for (const auto& [space, actions] :
       std::vector<std::pair<doom::ActionSpace, int>>{{doom::ActionSpace::kSingle, 4},
                                                      {doom::ActionSpace::kMulti, 8},
                                                      {doom::ActionSpace::kRight, 4}}) {
    doom::DoomConfig d;
    d.actions = space;
    d.frame_stack = 4;
    d.grey = false;
    const EnvConfig doom = ValidateEnvConfig(d);
    ASSERT_NE(DoomOf(doom), nullptr);
    EXPECT_EQ(GridOf(doom), nullptr);
    EXPECT_EQ(EnvName(doom), "doom-myway");
    EXPECT_EQ(MovesName(doom), std::string(doom::ActionSpaceName(space)));
    EXPECT_EQ(NumActionsOf(doom), actions);
    EXPECT_EQ(MaxActionsOf(doom), 525);  // 2100 tics of 4
    const ObservationSpec s = ObservationSpecOf(doom);
    EXPECT_EQ(s.channels, 12);  // RGB x 4 frames
    EXPECT_EQ(s.height, 42);
    EXPECT_EQ(s.width, 42);
    EXPECT_EQ(s.num_features, 0);
    EXPECT_EQ(MakeEnvironment(doom, 1)->num_actions(), actions);
    EXPECT_EQ(MakeObservationCodec(doom)->spec().map_floats(), s.map_floats());
  }
  EXPECT_EQ(EnvDescription(doom::DoomConfig{}), "doom-myway, single actions, sparse spawn");
}

TEST(EnvConfigTest, ValidationNamesTheBadField) {
  doom::DoomConfig d;
  d.frame_stack = 0;
  try {
    ValidateEnvConfig(d);
    FAIL() << "frame_stack 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame_stack"), std::string::npos) << e.what();
  }
  GridConfig g;
  g.size = 2;
  EXPECT_THROW(ValidateEnvConfig(g), InputError);
}

// The registry's grid is the same world as one built directly: the same seed plays the same
// maps, so runs from before the registry replay byte for byte.
TEST(EnvConfigTest, AGridFromTheRegistryPlaysTheSameEpisodes) {
  GridConfig config;
  config.moves = MoveStyle::kKing;
  const std::unique_ptr<Environment> made = MakeEnvironment(config, 17);
  GridWorld direct(config, 17);
  const ObservationSpec spec = direct.observation_spec();
  std::vector<float> a(spec.map_floats() + 2), b(spec.map_floats() + 2);
  for (int episode = 0; episode < 20; ++episode) {
    made->Reset();
    direct.Reset();
    made->WriteObservation(a.data(), a.data() + spec.map_floats());
    direct.WriteObservation(b.data(), b.data() + spec.map_floats());
    ASSERT_EQ(a, b) << "episode " << episode;
  }
}

TEST(EnvConfigTest, WithRewardChangesOnlyTheReward) {
  GridConfig g;
  g.reward = RewardKind::kDense;
  g.size = 9;
  const EnvConfig sparse = WithReward(g, RewardKind::kSparse);
  EXPECT_EQ(GridOf(sparse)->reward, RewardKind::kSparse);
  EXPECT_EQ(GridOf(sparse)->size, 9);
  doom::DoomConfig d;
  d.spawn = doom::SpawnRule::kDense;
  const EnvConfig dense = WithReward(d, RewardKind::kDense);
  EXPECT_EQ(DoomOf(dense)->reward, RewardKind::kDense);
  EXPECT_EQ(DoomOf(dense)->spawn, doom::SpawnRule::kDense);
}

}  // namespace
}  // namespace rilo::env
