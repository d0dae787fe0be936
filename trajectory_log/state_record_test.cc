#include "trajectory_log/state_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "env/doom/doom_world.h"
#include "env/doom/level.h"
#include "env/registry/env_config.h"
#include "tests/testing/temp_path.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::trajlog {
namespace {

env::doom::DoomConfig SmallDoom() {
  env::doom::DoomConfig d;
  d.spawn = env::doom::SpawnRule::kDense;
  d.frame_width = 16;
  d.frame_height = 12;
  d.frame_stack = 3;
  return d;
}

env::GridConfig GridP() {
  env::GridConfig g;
  g.kind = env::GridKind::kPartial;
  g.size = 9;
  g.moves = env::MoveStyle::kKing;
  return g;
}

// An episode of random actions, recorded as the actor records it, with the environment's own
// observation of every state beside it.
struct Recorded {
  Trajectory trajectory;
  std::vector<std::vector<float>> maps, features;
};

Recorded RandomEpisode(const env::EnvConfig& config, uint64_t seed, int max_steps) {
  const std::unique_ptr<env::Environment> world = env::MakeEnvironment(config, seed);
  const env::ObservationSpec spec = world->observation_spec();
  Rng rng(seed);
  Recorded r;
  auto observe = [&] {
    r.maps.emplace_back(spec.map_floats());
    r.features.emplace_back(static_cast<size_t>(spec.num_features));
    world->WriteObservation(r.maps.back().data(), r.features.back().data());
  };
  world->Reset();
  RecordEpisodeStart(*world, &r.trajectory);
  observe();
  for (int s = 0; s < max_steps && !world->done(); ++s) {
    world->Step(static_cast<int>(rng.Uniform(static_cast<uint32_t>(world->num_actions()))));
    RecordCurrentState(*world, &r.trajectory);
    observe();
  }
  return r;
}

// What the roles rebuild from a recorded trajectory is what the actor's environment showed,
// float for float: grids from layout and cells, doom-myway by drawing the poses again.
TEST(StateRecordTest, TheCodecRebuildsEveryObservationTheEnvironmentWrote) {
  for (const env::EnvConfig& config :
       {env::EnvConfig(env::GridConfig{}), env::EnvConfig(GridP()), env::EnvConfig(SmallDoom())}) {
    const env::EnvConfig valid = env::ValidateEnvConfig(config);
    const std::unique_ptr<env::ObservationCodec> codec = env::MakeObservationCodec(valid);
    const env::ObservationSpec spec = codec->spec();
    for (uint64_t seed = 1; seed <= 4; ++seed) {
      const Recorded r = RandomEpisode(valid, seed, 60);
      const int states = codec->Begin(StateRecordOf(r.trajectory));
      ASSERT_EQ(states, static_cast<int>(r.maps.size())) << env::EnvName(valid);
      EXPECT_EQ(StateCount(r.trajectory), states);
      std::vector<float> map(spec.map_floats()), features(static_cast<size_t>(spec.num_features));
      for (int s = 0; s < states; ++s) {
        codec->Write(s, map.data(), features.data());
        ASSERT_EQ(map, r.maps[static_cast<size_t>(s)]) << env::EnvName(valid) << " state " << s;
        ASSERT_EQ(features, r.features[static_cast<size_t>(s)]) << env::EnvName(valid);
      }
    }
  }
}

TEST(StateRecordTest, EachEnvironmentRecordsOnlyItsOwnFields) {
  const Recorded grid = RandomEpisode(env::GridConfig{}, 3, 10);
  EXPECT_GT(grid.trajectory.positions_size(), 1);
  EXPECT_EQ(grid.trajectory.poses_size(), 0);
  EXPECT_EQ(grid.trajectory.layout().cells().size(), 13u * 13u);
  const Recorded doom = RandomEpisode(SmallDoom(), 3, 10);
  EXPECT_EQ(doom.trajectory.positions_size(), 0);
  EXPECT_FALSE(doom.trajectory.has_layout());
  EXPECT_EQ(doom.trajectory.poses_size(), 3 * 11);
}

class DoomLogTest : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(path_); }
  // Writes `t` to a doom-myway log and reads it back tolerantly: whether it came back.
  bool SurvivesTheReader(const Trajectory& t) {
    std::filesystem::remove(path_);
    {
      TrajectoryLogWriter writer(path_, HeaderFor(SmallDoom(), "test", 1));
      writer.Append(t);
      writer.Close();
    }
    RecordReaderOptions options;
    options.mode = ReadMode::kTolerant;
    TrajectoryLogReader reader = TrajectoryLogReader::OpenFile(path_, options);
    EXPECT_EQ(reader.header().env(), "doom-myway");
    EXPECT_EQ(reader.header().doom().frame_stack(), 3);
    Trajectory back;
    const bool read = reader.Next(&back);
    EXPECT_EQ(reader.rejected_records(), read ? 0u : 1u) << reader.first_rejection();
    return read;
  }
  const std::string path_ = ::rilo::testing::TempPath("doom-log");
};

TEST_F(DoomLogTest, AGoodEpisodeReadsBackAndDamagedPosesAreRejected) {
  Trajectory t = RandomEpisode(SmallDoom(), 7, 30).trajectory;
  t.set_outcome(OUTCOME_TIMEOUT);
  EXPECT_TRUE(SurvivesTheReader(t));

  Trajectory nan = t;
  nan.set_poses(4, std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(SurvivesTheReader(nan));
  Trajectory ragged = t;
  ragged.add_poses(1.0f);  // not a multiple of 3
  EXPECT_FALSE(SurvivesTheReader(ragged));
  Trajectory in_wall = t;
  in_wall.set_poses(0, -100000.0f);  // outside the level
  EXPECT_FALSE(SurvivesTheReader(in_wall));
  Trajectory trap = t;
  trap.set_outcome(OUTCOME_TRAP);
  EXPECT_FALSE(SurvivesTheReader(trap));
  Trajectory goal_far_away = t;
  const int last = t.poses_size() - 3;
  ASSERT_FALSE(env::doom::MyWayHome().TouchesVest({t.poses(last), t.poses(last + 1)}));
  goal_far_away.set_outcome(OUTCOME_GOAL);
  EXPECT_FALSE(SurvivesTheReader(goal_far_away));
  Trajectory grid_fields = t;
  grid_fields.add_positions(3);
  EXPECT_FALSE(SurvivesTheReader(grid_fields));
  Trajectory short_actions = t;
  short_actions.add_actions(1);
  EXPECT_FALSE(SurvivesTheReader(short_actions));
}

TEST_F(DoomLogTest, AHeaderWithBadDoomSettingsIsRefused) {
  LogHeader header = HeaderFor(SmallDoom(), "test", 1);
  header.mutable_doom()->set_spawn("nowhere");
  {
    TrajectoryLogWriter writer(path_, header);
    writer.Close();
  }
  try {
    TrajectoryLogReader::OpenFile(path_);
    FAIL() << "a header with spawn 'nowhere' was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rilo::trajlog
