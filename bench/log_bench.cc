// Trajectory log speed: reading a planner demo log from the page cache, with both CRC checks,
// protobuf parsing and validation (the path every demo consumer takes), and the framing alone.
// bytes_per_second is file bytes; items_per_second is records.
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "common/crc32c.h"
#include "common/file_util.h"
#include "expert/demo_recorder.h"

namespace rilo::bench {
namespace {

const std::string& DemoLog() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() /
                           ("rilo_bench_demos_" + std::to_string(::getpid()) + ".tfrecord"))
                              .string();
    expert::DemoRecording recording;
    recording.episodes = 20000;
    recording.seed = 1;
    recording.out = p;
    recording.overwrite = true;
    expert::RecordPlannerDemos(recording);
    std::atexit([] { std::filesystem::remove(DemoLog()); });
    return p;
  }();
  return path;
}

void ReadDemoLog(benchmark::State& state) {
  const std::string& path = DemoLog();
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  int64_t records = 0;
  Trajectory t;
  for (auto _ : state) {
    auto reader = trajlog::TrajectoryLogReader::OpenFile(path);
    while (reader.Next(&t)) ++records;
    if (!reader.clean()) state.SkipWithError("damaged demo log");
  }
  state.SetBytesProcessed(bytes * state.iterations());
  state.SetItemsProcessed(records);
}

void ReadFramingOnly(benchmark::State& state) {
  const std::string& path = DemoLog();
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  int64_t records = 0;
  for (auto _ : state) {
    RecordReader reader = RecordReader::OpenFile(path);
    std::string_view payload;
    while (reader.Next(&payload)) ++records;
  }
  state.SetBytesProcessed(bytes * state.iterations());
  state.SetItemsProcessed(records);
  state.SetLabel(crc32c::UsesHardware() ? "crc32c: sse4.2" : "crc32c: table");
}

void WriteDemoLog(benchmark::State& state) {
  const std::string path = DemoLog() + ".write";
  int64_t records = 0;
  int64_t bytes = 0;
  for (auto _ : state) {
    expert::DemoRecording recording;
    recording.episodes = 5000;
    recording.out = path;
    recording.overwrite = true;
    const expert::DemoSummary s = expert::RecordPlannerDemos(recording);
    records += static_cast<int64_t>(s.stats.trajectories);
    bytes += static_cast<int64_t>(s.bytes);
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(records);
  state.SetBytesProcessed(bytes);
}

BENCHMARK(ReadDemoLog)->Name("BM_ReadDemoLog")->Unit(benchmark::kMillisecond);
BENCHMARK(ReadFramingOnly)->Name("BM_ReadFramingOnly")->Unit(benchmark::kMillisecond);
BENCHMARK(WriteDemoLog)->Name("BM_RecordPlannerDemos")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rilo::bench
