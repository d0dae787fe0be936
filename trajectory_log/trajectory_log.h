// Trajectory logs: files of rilo.LogRecord messages (proto/rilo/trajectory.proto) in TFRecord
// framing (common/record_io.h). The first record is always a LogHeader; the rest are
// Trajectory records. Demo recording writes them, `rilo log` inspects them, and the later
// roles (discriminator service, learner) read and write the same files.
// Thread safety: a writer or reader is used by one thread at a time.
#ifndef RILO_TRAJECTORY_LOG_TRAJECTORY_LOG_H_
#define RILO_TRAJECTORY_LOG_TRAJECTORY_LOG_H_

#include <cstdint>
#include <memory>
#include <string>

#include "common/record_io.h"
#include "env/environment.h"
#include "env/grid_map.h"
#include "env/observation_codec.h"
#include "rilo/trajectory.pb.h"

namespace rilo::trajlog {

inline constexpr SchemaVersion kSchemaVersion = SCHEMA_VERSION_1;

// A header stamped with the schema version and the current time.
LogHeader MakeHeader(const std::string& env, const std::string& move_style,
                     const std::string& producer, int grid_size, int max_actions, uint64_t seed);

class TrajectoryLogWriter {
 public:
  // Creates the file and writes `header` as its first record. Throws IoError / InputError.
  TrajectoryLogWriter(const std::string& path, const LogHeader& header,
                      RecordWriterOptions options = {});
  void Append(const Trajectory& trajectory);
  // Flushes, fsyncs and closes; the destructor does it too but can only print errors.
  void Close() { writer_.Close(); }
  uint64_t trajectories() const { return writer_.records_written() - 1; }
  uint64_t bytes() const { return writer_.bytes_written(); }

 private:
  void WriteRecord(const LogRecord& record);

  RecordWriter writer_;
  std::string scratch_;
  LogRecord record_;  // reused: no allocation per record once warm
};

class TrajectoryLogReader {
 public:
  // Reads the header; throws InputError (RecordFormatError for damaged framing) when the
  // first record is not a readable LogHeader of a known schema version, in either mode.
  explicit TrajectoryLogReader(std::unique_ptr<ByteSource> source,
                               RecordReaderOptions options = {});
  static TrajectoryLogReader OpenFile(const std::string& path, RecordReaderOptions options = {});

  const LogHeader& header() const { return header_; }

  // The next trajectory that passes the framing checks, parses, and is well formed
  // (Validate). Damage throws in strict mode; in tolerant
  // mode it is skipped and counted (framing_report(), rejected_records()).
  bool Next(Trajectory* trajectory);

  // Checks a trajectory against this log's header: ValidateGridTrajectory for grids, and for
  // doom-myway ValidateDoomTrajectory with the header's settings. Throws DataError.
  void Validate(const Trajectory& trajectory) const;

  // Byte offset of the record Next() returned last.
  uint64_t record_offset() const { return reader_.record_offset(); }
  const ReadReport& framing_report() const { return reader_.report(); }
  // Records whose framing was intact but whose content was not a valid trajectory.
  uint64_t rejected_records() const { return rejected_; }
  const std::string& first_rejection() const { return first_rejection_; }
  bool clean() const { return framing_report().clean() && rejected_ == 0; }
  // One line on what was read and what was dropped.
  std::string Summary() const;
  const std::string& source_name() const { return reader_.source_name(); }

 private:
  void Reject(const std::string& why);

  RecordReader reader_;
  ReadMode mode_;
  LogHeader header_;
  // doom-myway logs: the environment's codec, whose Check vouches for poses (null for grids).
  std::shared_ptr<const env::ObservationCodec> doom_states_;
  LogRecord record_;
  uint64_t rejected_ = 0;
  std::string first_rejection_;
};

// Starts `trajectory` (cleared first) on `map`: its layout, and the agent on map.start.
void BeginGridTrajectory(const env::GridMap& map, Trajectory* trajectory);
Outcome ToProtoOutcome(env::Outcome outcome);

// Counts over the trajectories of a log, for `rilo log stat` and demo recording.
struct LogStats {
  uint64_t trajectories = 0;
  uint64_t goals = 0;
  uint64_t traps = 0;
  uint64_t timeouts = 0;
  uint64_t actions = 0;          // over all trajectories
  uint64_t success_actions = 0;  // over those that reached the goal
  void Add(const Trajectory& trajectory);
  double success_rate() const;
  double mean_actions() const;
  double mean_success_actions() const;
};

// Checks a trajectory against its log header: layout size, cell codes, positions inside the
// grid and off traps (the last may be the trap that ended it), the learner fields' lengths.
// Throws InputError saying what is wrong.
void ValidateGridTrajectory(const Trajectory& trajectory, const LogHeader& header);
// The same for doom-myway: poses that `states` (the env's codec) accepts, no grid fields, at
// most the header's actions, a vest outcome only where the last pose touches the vest, no
// trap outcome, the learner fields' lengths. Throws DataError.
void ValidateDoomTrajectory(const Trajectory& trajectory, const LogHeader& header,
                            const env::ObservationCodec& states);

}  // namespace rilo::trajlog

#endif  // RILO_TRAJECTORY_LOG_TRAJECTORY_LOG_H_
