// Training curves: one row of named scalars per update, to <dir>/metrics.csv and to a
// TensorBoard event file <dir>/events.out.tfevents.<time>.<pid>.rilo (TFRecord framing of
// Event protos, proto/tensorboard/event.proto), so `tensorboard --logdir runs/` shows them.
// Thread safety: one writer per run, used by one thread.
#ifndef RILO_RUNNER_METRICS_WRITER_H_
#define RILO_RUNNER_METRICS_WRITER_H_

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "common/record_io.h"

namespace rilo::runner {

class MetricsWriter {
 public:
  // `columns` name the values of every row; the CSV gets "step" first. A fresh run
  // (resumed_step < 0) starts a new metrics.csv. A resumed run continues the existing one
  // after dropping its rows past `resumed_step`: a run killed between checkpoints wrote rows
  // for updates that the resumed run does again, and a step must not appear twice. The
  // earlier runs' TensorBoard event files are trimmed the same way. An existing metrics.csv
  // from before columns were added (its columns all among `columns`, in order) gets the new
  // ones, "nan" in its old rows. Throws InputError when it has other columns. A NaN value is
  // written to the CSV as "nan" and left out of the TensorBoard event (not known in that row).
  MetricsWriter(const std::string& dir, std::vector<std::string> columns, int64_t resumed_step);
  ~MetricsWriter();
  MetricsWriter(const MetricsWriter&) = delete;
  MetricsWriter& operator=(const MetricsWriter&) = delete;

  // Appends a row; the CSV's reaches the file before Write returns (not fsynced).
  void Write(int64_t step, const std::vector<double>& values);
  // Flushes the CSV and fsyncs the event file.
  void Flush();

  const std::string& events_path() const { return events_->path(); }

 private:
  std::vector<std::string> columns_;
  std::FILE* csv_ = nullptr;
  std::unique_ptr<RecordWriter> events_;
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_METRICS_WRITER_H_
