#include "expert/demo_recorder.h"

#include <unistd.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "common/error.h"
#include "env/planner.h"
#include "tests/testing/temp_path.h"

namespace rilo::expert {
namespace {

using ::rilo::testing::TempPath;

std::vector<Trajectory> ReadAll(const std::string& path, LogHeader* header) {
  auto reader = trajlog::TrajectoryLogReader::OpenFile(path);
  *header = reader.header();
  std::vector<Trajectory> out;
  Trajectory t;
  while (reader.Next(&t)) out.push_back(t);
  return out;
}

TEST(DemoRecorderTest, PlannerDemosAreOptimalStateOnlyAndReproducible) {
  for (env::MoveStyle style : {env::MoveStyle::kFourWay, env::MoveStyle::kKnight}) {
    DemoRecording recording;
    env::GridConfig grid;
    grid.kind = env::GridKind::kFull;
    grid.moves = style;
    recording.env = grid;
    recording.episodes = 300;
    recording.seed = 12;
    recording.out = TempPath("a");
    recording.overwrite = true;
    const DemoSummary summary = RecordPlannerDemos(recording);
    EXPECT_EQ(summary.stats.trajectories, 300u);

    LogHeader header;
    const std::vector<Trajectory> demos = ReadAll(recording.out, &header);
    ASSERT_EQ(demos.size(), 300u);
    EXPECT_EQ(header.env(), "grid-f");
    EXPECT_EQ(header.move_style(), env::MoveStyleName(style));
    EXPECT_EQ(header.max_actions(), 25);
    env::DistanceField d;
    for (const Trajectory& t : demos) {
      EXPECT_EQ(t.actions_size(), 0);  // states only, on purpose
      EXPECT_EQ(t.rewards_size(), 0);
      const env::GridMap map =
          env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
      env::ComputeDistances(map, env::MoveRulesOf(grid), &d);
      const int optimum = d.At(t.positions(0));
      if (optimum <= 25) {
        EXPECT_EQ(t.outcome(), OUTCOME_GOAL);
        EXPECT_EQ(t.positions_size() - 1, optimum);
      } else {
        EXPECT_EQ(t.outcome(), OUTCOME_TIMEOUT);  // the optimum needs more than allowed
      }
    }

    recording.out = TempPath("b");
    RecordPlannerDemos(recording);
    LogHeader header_b;
    const std::vector<Trajectory> again = ReadAll(recording.out, &header_b);
    ASSERT_EQ(again.size(), demos.size());
    for (size_t i = 0; i < demos.size(); ++i) {
      ASSERT_TRUE(google::protobuf::util::MessageDifferencer::Equals(demos[i], again[i]));
    }
    std::filesystem::remove(TempPath("a"));
    std::filesystem::remove(TempPath("b"));
  }
}

// The geodesic agent's demos: poses only, every one reaching the vest from the sparse spawn
// within the timeout, and the same log for the same seed.
TEST(DemoRecorderTest, GeodesicDemosReachTheVestWithPosesOnly) {
  DemoRecording recording;
  recording.env = env::doom::DoomConfig{};  // sparse spawn, single actions
  recording.episodes = 3;
  recording.seed = 5;
  recording.out = TempPath("geodesic");
  recording.overwrite = true;
  const DemoSummary summary = RecordGeodesicDemos(recording);
  EXPECT_EQ(summary.env, "doom-myway");
  EXPECT_EQ(summary.moves, "single");
  LogHeader header;
  const std::vector<Trajectory> demos = ReadAll(recording.out, &header);
  ASSERT_EQ(demos.size(), 3u);
  EXPECT_EQ(header.doom().spawn(), "sparse");
  EXPECT_EQ(header.max_actions(), 525);
  for (const Trajectory& t : demos) {
    EXPECT_EQ(t.outcome(), OUTCOME_GOAL);
    EXPECT_EQ(t.positions_size(), 0);
    EXPECT_EQ(t.actions_size(), 0);
    EXPECT_EQ(t.poses_size() % 3, 0);
    EXPECT_GT(t.poses_size() / 3, 50);  // about 76 actions (304 tics) from the sparse spawn
  }
  const std::string again = TempPath("geodesic-again");
  DemoRecording second = recording;
  second.out = again;
  RecordGeodesicDemos(second);
  LogHeader other;
  const std::vector<Trajectory> repeated = ReadAll(again, &other);
  ASSERT_EQ(repeated.size(), demos.size());
  for (size_t i = 0; i < demos.size(); ++i) {
    EXPECT_EQ(repeated[i].SerializeAsString(), demos[i].SerializeAsString());
  }
  // Each scripted expert plays its own kind of environment.
  DemoRecording grid = recording;
  grid.env = env::GridConfig{};
  EXPECT_THROW(RecordGeodesicDemos(grid), InputError);
  EXPECT_THROW(RecordPlannerDemos(recording), InputError);
  std::filesystem::remove(recording.out);
  std::filesystem::remove(again);
}

TEST(DemoRecorderTest, RefusesToOverwriteAnExistingLog) {
  DemoRecording recording;
  recording.episodes = 3;
  recording.out = TempPath("exists");
  recording.overwrite = true;
  RecordPlannerDemos(recording);
  recording.overwrite = false;
  EXPECT_THROW(RecordPlannerDemos(recording), InputError);
  std::filesystem::remove(recording.out);
}

}  // namespace
}  // namespace rilo::expert

namespace rilo::expert {
namespace {

// Stopped part way (Ctrl-C), the recorder closes a whole log whose header still says how many
// trajectories were requested, so a reader can tell it is partial.
TEST(DemoRecorderTest, AStoppedRecordingIsWholeAndSaysWhatWasRequested) {
  std::atomic<bool> stop{false};
  DemoRecording recording;
  recording.episodes = 1000;
  recording.out = testing::TempPath("stopped");
  recording.overwrite = true;
  recording.stop = &stop;
  uint64_t seen = 0;
  const DemoSummary summary = RecordPlannerDemos(recording, [&](uint64_t done) {
    seen = done;
    if (done == 40) stop.store(true);
  });
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(summary.stats.trajectories, 40u);
  EXPECT_EQ(seen, 40u);
  auto reader = trajlog::TrajectoryLogReader::OpenFile(recording.out);  // strict: whole
  EXPECT_EQ(reader.header().requested_trajectories(), 1000u);
  Trajectory t;
  uint64_t read = 0;
  while (reader.Next(&t)) ++read;
  EXPECT_EQ(read, 40u);
  std::filesystem::remove(recording.out);
}

}  // namespace
}  // namespace rilo::expert
