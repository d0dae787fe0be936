#include "trajectory_log/rotating_log.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "common/file_util.h"
#include "tests/testing/pacing_trajectory.h"
#include "tests/testing/temp_path.h"

namespace rilo::trajlog {
namespace {

namespace fs = std::filesystem;

LogHeader Header() { return MakeHeader("grid-f", "4-way", "rotating_log_test", 7, 25, 1); }

Trajectory Walk(int length) { return testing::PacingTrajectory(length); }

// Every trajectory of the files in name order, with a check that each file reads clean.
std::vector<int> ReadLengths(const fs::path& dir, std::vector<std::string>* names) {
  std::set<std::string> sorted;
  for (const auto& entry : fs::directory_iterator(dir)) sorted.insert(entry.path().string());
  std::vector<int> lengths;
  for (const std::string& path : sorted) {
    if (path.find(".tfrecord") == std::string::npos) continue;
    names->push_back(fs::path(path).filename().string());
    auto reader = TrajectoryLogReader::OpenFile(path);
    EXPECT_EQ(reader.header().producer(), "rotating_log_test");
    Trajectory t;
    while (reader.Next(&t)) {
      EXPECT_EQ(t.behaviour_log_probs_size(), t.actions_size());
      lengths.push_back(t.actions_size());
    }
    EXPECT_TRUE(reader.clean()) << path << ": " << reader.Summary();
  }
  return lengths;
}

class RotatingLogTest : public ::testing::Test {
 protected:
  void SetUp() override { fs::remove_all(dir_); }
  void TearDown() override { fs::remove_all(dir_); }
  const fs::path dir_ = testing::TempPath("rotating_log");
};

TEST_F(RotatingLogTest, RotatesPastTheSizeAndKeepsEveryTrajectoryInOrder) {
  std::vector<int> written;
  {
    RotatingTrajectoryLog log(dir_, "stream", Header(), 1000);
    for (int i = 0; i < 60; ++i) {
      written.push_back(1 + i % 20);
      log.Append(Walk(written.back()));
    }
    log.Close();
    EXPECT_EQ(log.trajectories(), 60u);
    EXPECT_GT(log.files(), 3);
  }
  std::vector<std::string> names;
  EXPECT_EQ(ReadLengths(dir_, &names), written);
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "stream-000000.tfrecord");
  // Each file but the last has passed the size, and none by more than one record.
  for (size_t i = 0; i + 1 < names.size(); ++i) {
    const auto size = fs::file_size(dir_ / names[i]);
    EXPECT_GE(size, 1000u) << names[i];
    EXPECT_LT(size, 1400u) << names[i];
  }
}

TEST_F(RotatingLogTest, ASecondLogContinuesTheNumberingAndReplacesNothing) {
  fs::create_directories(dir_);
  WriteStringToFile((dir_ / "other-000009.tfrecord").string(), "not ours");
  WriteStringToFile((dir_ / "stream-notes.txt").string(), "not ours either");
  {
    RotatingTrajectoryLog first(dir_, "stream", Header(), 1 << 20);
    first.Append(Walk(3));
    first.Close();
  }
  {
    RotatingTrajectoryLog second(dir_, "stream", Header(), 1 << 20);
    EXPECT_EQ(second.current_file().filename(), "stream-000001.tfrecord");
    second.Append(Walk(4));
    second.Close();
  }
  EXPECT_EQ(ReadFileToString((dir_ / "other-000009.tfrecord").string()), "not ours");
  auto reader = TrajectoryLogReader::OpenFile((dir_ / "stream-000000.tfrecord").string());
  Trajectory t;
  ASSERT_TRUE(reader.Next(&t));
  EXPECT_EQ(t.actions_size(), 3);
  EXPECT_FALSE(reader.Next(&t));
}

TEST_F(RotatingLogTest, AFolderThatCannotBeMadeIsAnIoError) {
  WriteStringToFile(dir_.string(), "a file where the folder should be");
  EXPECT_THROW(RotatingTrajectoryLog(dir_ / "records", "stream", Header(), 1000), IoError);
  fs::remove(dir_);
}

}  // namespace
}  // namespace rilo::trajlog
