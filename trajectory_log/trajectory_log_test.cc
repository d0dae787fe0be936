#include "trajectory_log/trajectory_log.h"

#include <unistd.h>

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <memory>

#include "common/file_util.h"
#include "env/grid_world.h"
#include "tests/testing/temp_path.h"

namespace rilo::trajlog {
namespace {

using ::rilo::testing::TempPath;

LogHeader TestHeader() { return MakeHeader("grid-f", "4-way", "test", 13, 25, 9); }

// A walk of a few random steps on generated maps.
std::vector<Trajectory> SomeTrajectories(int count) {
  env::GridConfig config;
  env::GridWorld world(config, 4);
  Rng rng(5);
  std::vector<Trajectory> out;
  for (int i = 0; i < count; ++i) {
    world.Reset();
    Trajectory t;
    BeginGridTrajectory(world.map(), &t);
    env::StepResult r;
    do {
      const int a = static_cast<int>(rng.Uniform(4));
      r = world.Step(a);
      t.add_positions(world.agent());
      t.add_actions(a);
      t.add_rewards(r.reward);
    } while (!r.done());
    t.set_outcome(ToProtoOutcome(r.outcome));
    out.push_back(t);
  }
  return out;
}

class TrajectoryLogTest : public ::testing::Test {
 protected:
  void SetUp() override { std::filesystem::remove(path_); }
  void TearDown() override { std::filesystem::remove(path_); }

  void Write(const std::vector<Trajectory>& trajectories) {
    TrajectoryLogWriter writer(path_, TestHeader());
    for (const Trajectory& t : trajectories) writer.Append(t);
    writer.Close();
    EXPECT_EQ(writer.trajectories(), trajectories.size());
  }

  const std::string path_ =
      TempPath(::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(TrajectoryLogTest, RoundTripKeepsHeaderAndEveryTrajectory) {
  const std::vector<Trajectory> written = SomeTrajectories(50);
  Write(written);
  auto reader = TrajectoryLogReader::OpenFile(path_);
  EXPECT_EQ(reader.header().env(), "grid-f");
  EXPECT_EQ(reader.header().move_style(), "4-way");
  EXPECT_EQ(reader.header().schema_version(), SCHEMA_VERSION_1);
  EXPECT_GT(reader.header().created_unix_ms(), 0);
  Trajectory t;
  for (const Trajectory& expected : written) {
    ASSERT_TRUE(reader.Next(&t));
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(t, expected));
  }
  EXPECT_FALSE(reader.Next(&t));
  EXPECT_TRUE(reader.clean());
}

TEST_F(TrajectoryLogTest, TornTailAfterACrashKeepsEveryCompleteTrajectory) {
  const std::vector<Trajectory> written = SomeTrajectories(20);
  Write(written);
  const std::string bytes = ReadFileToString(path_);
  WriteStringToFile(path_, bytes.substr(0, bytes.size() - 7));  // crash mid-append

  RecordReaderOptions tolerant;
  tolerant.mode = ReadMode::kTolerant;
  auto reader = TrajectoryLogReader::OpenFile(path_, tolerant);
  Trajectory t;
  size_t n = 0;
  while (reader.Next(&t)) ++n;
  EXPECT_EQ(n, written.size() - 1);
  EXPECT_GT(reader.framing_report().torn_tail_bytes, 0u);
  EXPECT_NE(reader.Summary().find("torn tail"), std::string::npos);

  auto strict = TrajectoryLogReader::OpenFile(path_);
  EXPECT_THROW(
      {
        while (strict.Next(&t)) {
        }
      },
      RecordFormatError);
}

TEST_F(TrajectoryLogTest, IntactFramingAroundBadContentIsRejectedNotReturned) {
  Trajectory good = SomeTrajectories(1)[0];
  Trajectory off_grid = good;
  off_grid.set_positions(0, 500);
  Trajectory on_trap = good;
  on_trap.set_positions(0, 0);  // the corner is a border trap
  Trajectory bad_cells = good;
  bad_cells.mutable_layout()->set_cells("short");
  Trajectory bad_actions = good;
  bad_actions.add_actions(1);
  // One value more than there are actions.
  Trajectory bad_imitation = good;
  Trajectory bad_log_probs = good;
  for (int i = 0; i <= good.actions_size(); ++i) {
    bad_imitation.add_imitation_rewards(0.5f);
    bad_log_probs.add_behaviour_log_probs(-0.1f);
  }
  {
    TrajectoryLogWriter writer(path_, TestHeader());
    for (const Trajectory* t : {&good, &off_grid, &on_trap, &bad_cells, &bad_actions,
                                &bad_imitation, &bad_log_probs, &good}) {
      writer.Append(*t);
    }
  }
  // And a record whose CRC is fine but which is no LogRecord at all.
  std::string bytes = ReadFileToString(path_);
  AppendFramedRecord("\xff\xff\xff", &bytes);
  WriteStringToFile(path_, bytes);

  RecordReaderOptions tolerant;
  tolerant.mode = ReadMode::kTolerant;
  auto reader = TrajectoryLogReader::OpenFile(path_, tolerant);
  Trajectory t;
  int returned = 0;
  while (reader.Next(&t)) {
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(t, good));
    ++returned;
  }
  EXPECT_EQ(returned, 2);
  EXPECT_EQ(reader.rejected_records(), 7u);
  EXPECT_TRUE(reader.framing_report().clean());
  EXPECT_FALSE(reader.clean());

  auto strict = TrajectoryLogReader::OpenFile(path_);
  ASSERT_TRUE(strict.Next(&t));
  try {
    strict.Next(&t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the grid"), std::string::npos) << e.what();
  }
}

TEST_F(TrajectoryLogTest, FilesThatAreNotOurLogsAreRefused) {
  WriteStringToFile(path_, "");
  EXPECT_THROW(TrajectoryLogReader::OpenFile(path_), InputError);

  std::string bytes;
  AppendFramedRecord("not a header", &bytes);
  WriteStringToFile(path_, bytes);
  EXPECT_THROW(TrajectoryLogReader::OpenFile(path_), InputError);

  LogRecord future;
  *future.mutable_header() = TestHeader();
  future.mutable_header()->set_schema_version(static_cast<SchemaVersion>(7));
  bytes.clear();
  AppendFramedRecord(future.SerializeAsString(), &bytes);
  WriteStringToFile(path_, bytes);
  try {
    TrajectoryLogReader::OpenFile(path_);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 7"), std::string::npos) << e.what();
  }

  // A damaged header is refused even by a tolerant reader: nothing after it can be trusted.
  std::filesystem::remove(path_);
  Write(SomeTrajectories(2));
  bytes = ReadFileToString(path_);
  bytes[14] = static_cast<char>(bytes[14] ^ 1);
  WriteStringToFile(path_, bytes);
  RecordReaderOptions tolerant;
  tolerant.mode = ReadMode::kTolerant;
  EXPECT_THROW(TrajectoryLogReader::OpenFile(path_, tolerant), InputError);
}

TEST(ValidateGridTrajectoryTest, EveryUnknownCellCodeAndAnyGoalCountButOneIsRefused) {
  const Trajectory good = SomeTrajectories(1)[0];
  const LogHeader header = TestHeader();
  ValidateGridTrajectory(good, header);
  const std::string& cells = good.layout().cells();
  for (size_t at = 0; at < cells.size(); ++at) {
    if (cells[at] == static_cast<char>(env::CellCode::kGoal)) continue;
    for (int code : {3, 4, 7, 0x80, 0xfe, 0xff}) {
      Trajectory bad = good;
      (*bad.mutable_layout()->mutable_cells())[at] = static_cast<char>(code);
      EXPECT_THROW(ValidateGridTrajectory(bad, header), InputError) << at << " " << code;
    }
    Trajectory two_goals = good;
    (*two_goals.mutable_layout()->mutable_cells())[at] = static_cast<char>(env::CellCode::kGoal);
    EXPECT_THROW(ValidateGridTrajectory(two_goals, header), InputError) << at;
  }
  Trajectory no_goal = good;
  for (char& c : *no_goal.mutable_layout()->mutable_cells()) {
    if (c == static_cast<char>(env::CellCode::kGoal)) c = static_cast<char>(env::CellCode::kEmpty);
  }
  EXPECT_THROW(ValidateGridTrajectory(no_goal, header), InputError);
}

TEST_F(TrajectoryLogTest, RecordsWithExtraFieldsTakeTheGeneralPathAndReadTheSame) {
  const Trajectory good = SomeTrajectories(1)[0];
  LogRecord record;
  *record.mutable_header() = TestHeader();
  std::string bytes;
  AppendFramedRecord(record.SerializeAsString(), &bytes);
  *record.mutable_trajectory() = good;
  // An unknown varint field 15 after the trajectory, as a newer writer might add.
  AppendFramedRecord(record.SerializeAsString() + std::string("\x78\x01", 2), &bytes);
  // The trajectory field split in two occurrences, which protobuf merges.
  Trajectory first_half;
  *first_half.mutable_layout() = good.layout();
  Trajectory second_half = good;
  second_half.clear_layout();
  LogRecord a;
  *a.mutable_trajectory() = first_half;
  LogRecord b;
  *b.mutable_trajectory() = second_half;
  AppendFramedRecord(a.SerializeAsString() + b.SerializeAsString(), &bytes);
  WriteStringToFile(path_, bytes);

  auto reader = TrajectoryLogReader::OpenFile(path_);
  Trajectory t;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(reader.Next(&t)) << i;
    t.DiscardUnknownFields();
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(t, good)) << i;
  }
  EXPECT_FALSE(reader.Next(&t));
}

TEST(LogStatsTest, CountsOutcomesAndLengths) {
  LogStats stats;
  Trajectory goal;
  for (int p : {1, 2, 3}) goal.add_positions(p);
  goal.set_outcome(OUTCOME_GOAL);
  Trajectory trap;
  for (int p : {1, 1}) trap.add_positions(p);
  trap.set_outcome(OUTCOME_TRAP);
  stats.Add(goal);
  stats.Add(trap);
  EXPECT_EQ(stats.trajectories, 2u);
  EXPECT_DOUBLE_EQ(stats.success_rate(), 0.5);
  EXPECT_DOUBLE_EQ(stats.mean_actions(), 1.5);
  EXPECT_DOUBLE_EQ(stats.mean_success_actions(), 2.0);
}

}  // namespace
}  // namespace rilo::trajlog

namespace rilo::trajlog {
namespace {

// A learner's timeout: 25 moves, then the action past the limit, which is not carried out, so
// the last state repeats the one before. Such episodes were rejected (only a trap could end
// with a repeat), so every recorded learner stream lost its timeouts.
TEST(ValidateGridTrajectoryTest, ATimeoutEndsWhereTheAgentStood) {
  env::GridConfig config;
  config.trap_probability = 0;
  env::GridWorld world(config, 3);
  world.Reset();
  Trajectory t;
  BeginGridTrajectory(world.map(), &t);
  // Pace between the start and a free neighbour until the limit ends the episode.
  int action = -1;
  for (int a = 0; a < world.num_actions() && action < 0; ++a) {
    env::GridWorld probe(config, 3);
    probe.Reset();
    if (!probe.Step(a).done()) action = a;
  }
  ASSERT_GE(action, 0);
  const int back = (action + 2) % 4;  // the 4-way move opposite
  env::StepResult r;
  int steps = 0;
  do {
    const int a = steps % 2 == 0 ? action : back;
    r = world.Step(a);
    t.add_positions(world.agent());
    t.add_actions(a);
    t.add_rewards(r.reward);
    ++steps;
  } while (!r.done());
  t.set_outcome(ToProtoOutcome(r.outcome));
  ASSERT_EQ(t.outcome(), OUTCOME_TIMEOUT);
  ASSERT_EQ(t.positions(t.positions_size() - 1), t.positions(t.positions_size() - 2));
  const LogHeader header = MakeHeader("grid-f", "4-way", "test", 13, 25, 3);
  EXPECT_NO_THROW(ValidateGridTrajectory(t, header));
  // A repeat anywhere else, or at the end of a goal, is still no move.
  Trajectory inside = t;
  inside.set_positions(2, inside.positions(1));
  EXPECT_THROW(ValidateGridTrajectory(inside, header), DataError);
}

// Consecutive states must be one move of the header's style apart: a 4-way log with a jump
// in it is refused record by record (it used to read fine and give an optimum ratio of 0.33).
TEST_F(TrajectoryLogTest, MovesOutsideTheHeadersStyleAreRejected) {
  std::vector<Trajectory> trajectories = SomeTrajectories(3);
  Trajectory& bad = trajectories[1];
  // Replace the walk by a start and a jump two columns over (both free cells).
  const std::string& cells = bad.layout().cells();
  const int width = bad.layout().width();
  int from = -1;
  for (int c = width; c + 2 < static_cast<int>(cells.size()); ++c) {
    if (cells[c] == 0 && cells[c + 2] == 0 && c % width + 2 < width) {
      from = c;
      break;
    }
  }
  ASSERT_GE(from, 0);
  bad.clear_positions();
  bad.clear_actions();
  bad.clear_rewards();
  bad.add_positions(from);
  bad.add_positions(from + 2);
  bad.set_outcome(OUTCOME_TIMEOUT);
  Write(trajectories);
  RecordReaderOptions tolerant;
  tolerant.mode = ReadMode::kTolerant;
  TrajectoryLogReader reader = TrajectoryLogReader::OpenFile(path_, tolerant);
  Trajectory t;
  int read = 0;
  while (reader.Next(&t)) ++read;
  EXPECT_EQ(read, 2);
  EXPECT_EQ(reader.rejected_records(), 1u);
  EXPECT_NE(reader.Summary().find("a move of (0, 2) rows/columns is not a 4-way move"),
            std::string::npos)
      << reader.Summary();
  EXPECT_THROW(
      {
        TrajectoryLogReader strict = TrajectoryLogReader::OpenFile(path_);
        while (strict.Next(&t)) {
        }
      },
      InputError);
}

// An endless input without a header at its start (/dev/zero) is refused at once.
TEST(TrajectoryLogReaderTest, AnEndlessFileWithoutAHeaderIsRefusedAtOnce) {
  class Zeros final : public ByteSource {
   public:
    explicit Zeros(size_t* read) : read_(read) {}
    size_t Read(char* dst, size_t size) override {
      *read_ += size;
      if (*read_ > (size_t{64} << 20)) return 0;  // a bound for the test, never reached
      std::memset(dst, 0, size);
      return size;
    }
    const std::string& name() const override { return name_; }

   private:
    size_t* read_;
    std::string name_ = "/dev/zero";
  };
  size_t read = 0;
  auto zeros = std::make_unique<Zeros>(&read);
  RecordReaderOptions tolerant;
  tolerant.mode = ReadMode::kTolerant;
  tolerant.buffer_bytes = 1 << 16;
  try {
    TrajectoryLogReader reader(std::move(zeros), tolerant);
    FAIL() << "a file of zeros was read as a log";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: no readable log header"), std::string::npos)
        << e.what();
  }
  EXPECT_LE(read, size_t{1} << 20);
}

}  // namespace
}  // namespace rilo::trajlog
