#include "runner/metrics_writer.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/check.h"
#include "common/error.h"
#include "common/file_util.h"
#include "tensorboard/event.pb.h"

namespace rilo::runner {
namespace {

double WallTime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Keeps the header and the rows whose step is at most `last_step`; returns whether the file
// had a header to keep.
bool TrimRows(const std::string& path, int64_t last_step) {
  std::ifstream in(path);
  std::string line, kept;
  if (!std::getline(in, line)) return false;
  kept = line + "\n";
  int64_t dropped = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (std::strtoll(line.c_str(), nullptr, 10) <= last_step) {
      kept += line + "\n";
    } else {
      ++dropped;
    }
  }
  if (dropped > 0) WriteFileAtomically(path, kept);
  return true;
}

// Drops the events of an earlier run's TensorBoard file whose step is past `last_step`, as
// TrimRows does for the CSV, so that no step shows twice. Damaged records are dropped too
// (the file is rewritten only from verified ones).
void TrimEvents(const std::string& path, int64_t last_step) {
  RecordReaderOptions options;
  options.mode = ReadMode::kTolerant;
  RecordReader reader = RecordReader::OpenFile(path, options);
  std::string kept;
  uint64_t dropped = 0;
  std::string_view payload;
  while (reader.Next(&payload)) {
    tensorboard::Event event;
    if (event.ParseFromArray(payload.data(), static_cast<int>(payload.size())) &&
        event.has_summary() && event.step() > last_step) {
      ++dropped;
      continue;
    }
    AppendFramedRecord(payload, &kept);
  }
  if (dropped > 0 || !reader.report().clean()) WriteFileAtomically(path, kept);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? comma : comma - start));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// A metrics.csv written by an older rilo lacks the columns added since (the message counters,
// say). When every old column is among the new ones, in the same order, the file gets the new
// header and "nan" (not known then) in the old rows' new columns, so the run resumes. Returns
// false, touching nothing, when the old columns do not fit that way.
bool AddNewColumns(const std::string& path, const std::string& old_header,
                   const std::string& new_header) {
  const std::vector<std::string> old_columns = SplitCsvLine(old_header);
  const std::vector<std::string> new_columns = SplitCsvLine(new_header);
  std::vector<int> source(new_columns.size(), -1);  // for each new column, its old index
  size_t next_old = 0;
  for (size_t i = 0; i < new_columns.size() && next_old < old_columns.size(); ++i) {
    if (new_columns[i] == old_columns[next_old]) source[i] = static_cast<int>(next_old++);
  }
  if (next_old != old_columns.size()) return false;
  std::ifstream in(path);
  std::string line, rewritten = new_header + "\n";
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitCsvLine(line);
    if (fields.size() != old_columns.size()) return false;  // a torn row: leave it to the reader
    for (size_t i = 0; i < new_columns.size(); ++i) {
      if (i > 0) rewritten += ",";
      rewritten += source[i] >= 0 ? fields[static_cast<size_t>(source[i])] : "nan";
    }
    rewritten += "\n";
  }
  WriteFileAtomically(path, rewritten);
  return true;
}

}  // namespace

MetricsWriter::MetricsWriter(const std::string& dir, std::vector<std::string> columns,
                             int64_t resumed_step)
    : columns_(std::move(columns)) {
  const std::filesystem::path csv_path = std::filesystem::path(dir) / "metrics.csv";
  const bool had_rows = resumed_step >= 0 && std::filesystem::exists(csv_path) &&
                        TrimRows(csv_path.string(), resumed_step);
  if (had_rows) {
    // Rows of another shape under the old header would be misread by every reader.
    std::string header = "step", old;
    for (const std::string& c : columns_) header += "," + c;
    std::ifstream in(csv_path);
    std::getline(in, old);
    if (old != header && !AddNewColumns(csv_path.string(), old, header)) {
      throw InputError(csv_path.string() + " has the columns \"" + old +
                       "\"; this session writes \"" + header +
                       "\" (another kind of run?); resume the run as it was started");
    }
  }
  csv_ = std::fopen(csv_path.c_str(), had_rows ? "a" : "w");
  if (csv_ == nullptr) throw IoError("cannot open " + csv_path.string());
  if (!had_rows) {
    std::fprintf(csv_, "step");
    for (const std::string& c : columns_) std::fprintf(csv_, ",%s", c.c_str());
    std::fprintf(csv_, "\n");
  }
  if (resumed_step >= 0) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().filename().string().rfind("events.out.tfevents.", 0) == 0) {
        TrimEvents(entry.path().string(), resumed_step);
      }
    }
  }
  const auto now = static_cast<long long>(WallTime());
  // TensorBoard reads every file with "tfevents" in its name. A session that starts in the
  // same second as the one before it in this process (a quick resume) gets a numbered name.
  const std::string stem =
      "events.out.tfevents." + std::to_string(now) + "." + std::to_string(::getpid());
  std::filesystem::path events = std::filesystem::path(dir) / (stem + ".rilo");
  for (int n = 1; std::filesystem::exists(events); ++n) {
    events = std::filesystem::path(dir) / (stem + "." + std::to_string(n) + ".rilo");
  }
  events_ = std::make_unique<RecordWriter>(events.string());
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
    std::fprintf(csv_, ",%.10g", values[i]);  // counters stay exact to 1e10
    if (std::isnan(values[i])) continue;      // not known in this row: no point in TensorBoard
    tensorboard::SummaryValue* v = summary->add_value();
    v->set_tag(columns_[i]);
    v->set_simple_value(static_cast<float>(values[i]));
  }
  std::fprintf(csv_, "\n");
  // Each row reaches the file at once, for `tail -f` and plots of a running job: a doom-myway
  // update takes seconds, and stdio's 4 KiB buffer held 25 rows (minutes) until a checkpoint.
  std::fflush(csv_);
  events_->Write(event.SerializeAsString());
}

void MetricsWriter::Flush() {
  std::fflush(csv_);
  events_->Sync();
}

}  // namespace rilo::runner
