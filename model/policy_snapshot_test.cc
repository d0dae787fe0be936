#include "model/policy_snapshot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace rilo::model {
namespace {

std::string TempFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("rilo-snapshot-test-" + std::to_string(getpid()) + "-" + name))
      .string();
}

env::GridConfig GridP() {
  env::GridConfig g;
  g.kind = env::GridKind::kPartial;
  g.moves = env::MoveStyle::kKnight;
  g.size = 9;
  return env::ValidateGridConfig(g);
}

// The environment's rules travel with the policy, so `rilo eval` and `rilo demos --expert`
// play it under the rules it trained on.
TEST(PolicySnapshotTest, TheEnvironmentsRulesRoundTrip) {
  for (const env::WallRule rule : {env::WallRule::kPaper, env::WallRule::kOverWalls}) {
    env::GridConfig g = GridP();
    g.wall_rule = rule;
    g.start_cells = env::StartCells::kLeftTriangle;
    const std::string path = TempFile(std::string(env::WallRuleName(rule)));
    WriteSnapshot(path, MakeSnapshot(g, PolicyNetworkConfig{}, PolicyUpdate{}, 7));
    const LoadedPolicy p = ReadSnapshot(path);
    ASSERT_NE(env::GridOf(p.env), nullptr);
    EXPECT_EQ(env::GridOf(p.env)->wall_rule, rule);
    EXPECT_EQ(env::GridOf(p.env)->start_cells, env::StartCells::kLeftTriangle);
    EXPECT_EQ(env::GridOf(p.env)->kind, env::GridKind::kPartial);
    EXPECT_EQ(p.env_steps, 7u);
    std::filesystem::remove(path);
  }
}

// doom-myway's settings and the pixel encoder travel with the policy too.
TEST(PolicySnapshotTest, DoomSettingsRoundTrip) {
  env::doom::DoomConfig d;
  d.actions = env::doom::ActionSpace::kRight;
  d.spawn = env::doom::SpawnRule::kDense;
  d.reward = env::RewardKind::kDense;
  d.dense_scale = 800;
  d.action_repeat = 3;
  d.timeout_tics = 1000;
  d.frame_width = 40;
  d.frame_height = 30;
  d.grey = true;
  d.frame_stack = 2;
  PolicyNetworkConfig net;
  net.encoder = Encoder::kPixels;
  net.conv_layers = 4;
  net.channels = 32;
  const std::string path = TempFile("doom");
  WriteSnapshot(path, MakeSnapshot(d, net, PolicyUpdate{}, 9));
  const LoadedPolicy p = ReadSnapshot(path);
  const env::doom::DoomConfig* back = env::DoomOf(p.env);
  ASSERT_NE(back, nullptr);
  EXPECT_EQ(back->actions, d.actions);
  EXPECT_EQ(back->spawn, d.spawn);
  EXPECT_EQ(back->reward, d.reward);
  EXPECT_EQ(back->dense_scale, d.dense_scale);
  EXPECT_EQ(back->action_repeat, d.action_repeat);
  EXPECT_EQ(back->timeout_tics, d.timeout_tics);
  EXPECT_EQ(back->frame_width, d.frame_width);
  EXPECT_EQ(back->frame_height, d.frame_height);
  EXPECT_EQ(back->grey, d.grey);
  EXPECT_EQ(back->frame_stack, d.frame_stack);
  EXPECT_EQ(p.network.encoder, Encoder::kPixels);
  EXPECT_EQ(p.network.channels, 32);
  std::filesystem::remove(path);
}

// A policy from before the fields existed has neither; it trained when only landings counted
// and on the left triangle.
TEST(PolicySnapshotTest, APolicyWithoutTheRulesLoadsUnderTheOldOnes) {
  PolicySnapshot s = MakeSnapshot(GridP(), PolicyNetworkConfig{}, PolicyUpdate{}, 0);
  s.clear_wall_rule();
  s.clear_start_cells();
  const std::string path = TempFile("old");
  WriteSnapshot(path, s);
  const LoadedPolicy p = ReadSnapshot(path);
  ASSERT_NE(env::GridOf(p.env), nullptr);
  EXPECT_EQ(env::GridOf(p.env)->wall_rule, env::WallRule::kOverWalls);
  EXPECT_EQ(env::GridOf(p.env)->start_cells, env::StartCells::kLeftTriangle);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rilo::model
