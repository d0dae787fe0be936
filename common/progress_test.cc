#include "common/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace rilo {
namespace {

// What a reporter printed to a temporary file (not a terminal: whole lines).
template <typename Body>
std::string Printed(Body body) {
  std::FILE* f = std::tmpfile();
  body(f);
  std::rewind(f);
  std::string text;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, f) != nullptr) text += buffer;
  std::fclose(f);
  return text;
}

TEST(ProgressReporterTest, FinalLineShowsCountsAndPercent) {
  const std::string line = Printed([](std::FILE* f) {
    ProgressReporter progress("demos", 200, "episodes", f);
    progress.Finish(50, "seed 3");
  });
  EXPECT_NE(line.find("demos: 50/200 episodes (25.0%)"), std::string::npos) << line;
  EXPECT_NE(line.find(", seed 3\n"), std::string::npos) << line;
}

TEST(ProgressReporterTest, ResumedWorkCountsOnlyWhatIsDoneHere) {
  // Everything up to 900 came from an earlier run: nothing was done here yet, so the rate is
  // zero (not 900 over a few microseconds).
  const std::string resumed = Printed([](std::FILE* f) {
    ProgressReporter progress("train", 1000, "steps", f);
    progress.ResumeFrom(900);
    progress.Finish(900);
  });
  EXPECT_NE(resumed.find("(90.0%), 0 steps/s"), std::string::npos) << resumed;
  const std::string fresh = Printed([](std::FILE* f) {
    ProgressReporter progress("train", 1000, "steps", f);
    progress.Finish(900);
  });
  EXPECT_EQ(fresh.find("(90.0%), 0 steps/s"), std::string::npos) << fresh;
}

TEST(FormatDurationTest, ReadableUnits) {
  EXPECT_EQ(FormatDuration(12.34), "12.3s");
  EXPECT_EQ(FormatDuration(185), "3m05s");
  EXPECT_EQ(FormatDuration(3720), "1h02m");
}

}  // namespace
}  // namespace rilo
