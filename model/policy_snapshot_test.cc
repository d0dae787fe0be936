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
    EXPECT_EQ(p.env.wall_rule, rule);
    EXPECT_EQ(p.env.start_cells, env::StartCells::kLeftTriangle);
    EXPECT_EQ(p.env.kind, env::GridKind::kPartial);
    EXPECT_EQ(p.env_steps, 7u);
    std::filesystem::remove(path);
  }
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
  EXPECT_EQ(p.env.wall_rule, env::WallRule::kOverWalls);
  EXPECT_EQ(p.env.start_cells, env::StartCells::kLeftTriangle);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rilo::model
