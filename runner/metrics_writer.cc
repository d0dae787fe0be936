#include "runner/metrics_writer.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "common/check.h"
#include "common/error.h"
#include "tensorboard/event.pb.h"

namespace rilo::runner {
namespace {

double WallTime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

MetricsWriter::MetricsWriter(const std::string& dir, std::vector<std::string> columns, bool append)
    : columns_(std::move(columns)) {
  const std::filesystem::path csv_path = std::filesystem::path(dir) / "metrics.csv";
  const bool had_rows = append && std::filesystem::exists(csv_path);
  csv_ = std::fopen(csv_path.c_str(), had_rows ? "a" : "w");
  if (csv_ == nullptr) throw IoError("cannot open " + csv_path.string());
  if (!had_rows) {
    std::fprintf(csv_, "step");
    for (const std::string& c : columns_) std::fprintf(csv_, ",%s", c.c_str());
    std::fprintf(csv_, "\n");
  }
  const auto now = static_cast<long long>(WallTime());
  const std::string events =
      (std::filesystem::path(dir) /
       ("events.out.tfevents." + std::to_string(now) + "." + std::to_string(::getpid()) + ".rilo"))
          .string();
  events_ = std::make_unique<RecordWriter>(events);
  tensorboard::Event first;
  first.set_wall_time(WallTime());
  first.set_file_version("brain.Event:2");
  events_->Write(first.SerializeAsString());
}

MetricsWriter::~MetricsWriter() {
  if (csv_ != nullptr) std::fclose(csv_);
}

void MetricsWriter::Write(int64_t step, const std::vector<double>& values) {
  RILO_CHECK_EQ(values.size(), columns_.size());
  std::fprintf(csv_, "%lld", static_cast<long long>(step));
  tensorboard::Event event;
  event.set_wall_time(WallTime());
  event.set_step(step);
  tensorboard::Summary* summary = event.mutable_summary();
  for (size_t i = 0; i < values.size(); ++i) {
    std::fprintf(csv_, ",%.6g", values[i]);
    tensorboard::SummaryValue* v = summary->add_value();
    v->set_tag(columns_[i]);
    v->set_simple_value(static_cast<float>(values[i]));
  }
  std::fprintf(csv_, "\n");
  events_->Write(event.SerializeAsString());
}

void MetricsWriter::Flush() {
  std::fflush(csv_);
  events_->Sync();
}

}  // namespace rilo::runner
