#include "trajectory_log/trajectory_log.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <span>

#include "common/check.h"
#include "env/doom/level.h"
#include "env/grid_map.h"
#include "env/move_style.h"
#include "env/registry/env_config.h"
#include "env/registry/env_settings.h"
#include "trajectory_log/state_record.h"

namespace rilo::trajlog {

LogHeader MakeHeader(const std::string& env, const std::string& move_style,
                     const std::string& producer, int grid_size, int max_actions, uint64_t seed) {
  LogHeader header;
  header.set_schema_version(kSchemaVersion);
  header.set_env(env);
  header.set_move_style(move_style);
  header.set_producer(producer);
  header.set_created_unix_ms(std::chrono::duration_cast<std::chrono::milliseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count());
  header.set_grid_size(grid_size);
  header.set_max_actions(max_actions);
  header.set_seed(seed);
  return header;
}

// ---------------------------------------------------------------------------------------------
// Writer

TrajectoryLogWriter::TrajectoryLogWriter(const std::string& path, const LogHeader& header,
                                         RecordWriterOptions options)
    : writer_(path, options) {
  RILO_CHECK_EQ(header.schema_version(), kSchemaVersion);
  *record_.mutable_header() = header;
  WriteRecord(record_);
  record_.clear_header();
}

void TrajectoryLogWriter::Append(const Trajectory& trajectory) {
  *record_.mutable_trajectory() = trajectory;
  WriteRecord(record_);
}

void TrajectoryLogWriter::WriteRecord(const LogRecord& record) {
  scratch_.clear();
  RILO_CHECK(record.SerializeToString(&scratch_));
  writer_.Write(scratch_);
}

// ---------------------------------------------------------------------------------------------
// Reader

TrajectoryLogReader::TrajectoryLogReader(std::unique_ptr<ByteSource> source,
                                         RecordReaderOptions options)
    : reader_(std::move(source), options), mode_(options.mode) {
  std::string_view payload;
  // The header decides how everything after it is read, so it must be intact in both modes.
  // Read strictly, so that a file without a header at its start (a foreign file, /dev/zero)
  // is refused at once instead of searched to its end.
  bool have = false;
  reader_.SetMode(ReadMode::kStrict);
  try {
    have = reader_.Next(&payload);
  } catch (const RecordFormatError& e) {
    throw DataError(reader_.source_name() + ": no readable log header (" + e.what() + ")");
  }
  reader_.SetMode(mode_);
  if (!reader_.report().clean()) {
    throw DataError(reader_.source_name() + ": no readable log header (" +
                    reader_.report().problems.front().Describe() + ")");
  }
  if (!have) throw DataError(reader_.source_name() + ": empty log, expected a header record");
  if (!record_.ParseFromArray(payload.data(), static_cast<int>(payload.size())) ||
      !record_.has_header()) {
    throw DataError(reader_.source_name() +
                    ": first record is not a rilo LogHeader (not a rilo trajectory log?)");
  }
  header_ = record_.header();
  if (header_.schema_version() != kSchemaVersion) {
    throw DataError(reader_.source_name() + ": schema version " +
                    std::to_string(header_.schema_version()) +
                    " is not supported; accepted: " + std::to_string(kSchemaVersion));
  }
  if (header_.env() == "doom-myway") {
    try {
      doom_states_ =
          env::MakeObservationCodec(env::DoomConfigOf(header_.doom(), header_.move_style()));
    } catch (const InputError& e) {
      throw DataError(reader_.source_name() + ": header: doom-myway settings: " + e.what());
    }
    return;
  }
  if (header_.grid_size() < 1 || header_.grid_size() > env::kMaxSide) {
    throw DataError(reader_.source_name() + ": header grid size " +
                    std::to_string(header_.grid_size()) + " is out of range; accepted: 1 to " +
                    std::to_string(env::kMaxSide));
  }
  try {
    env::ParseMoveStyle(header_.move_style());
  } catch (const InputError& e) {
    throw DataError(reader_.source_name() + ": header: " + e.what());
  }
}

void TrajectoryLogReader::Validate(const Trajectory& trajectory) const {
  if (doom_states_) {
    ValidateDoomTrajectory(trajectory, header_, *doom_states_);
  } else {
    ValidateGridTrajectory(trajectory, header_);
  }
}

TrajectoryLogReader TrajectoryLogReader::OpenFile(const std::string& path,
                                                  RecordReaderOptions options) {
  return TrajectoryLogReader(OpenFileSource(path), options);
}

void TrajectoryLogReader::Reject(const std::string& why) {
  const std::string message = reader_.source_name() + ": record at offset " +
                              std::to_string(reader_.record_offset()) + ": " + why;
  if (mode_ == ReadMode::kStrict) throw DataError(message);
  if (rejected_++ == 0) first_rejection_ = message;
}

namespace {

// A LogRecord that holds only a trajectory serializes as tag 0x12, the varint length, and the
// trajectory's bytes. Returns those bytes, or an empty view for any other payload.
std::string_view TrajectoryBytes(std::string_view payload) {
  constexpr unsigned char kTrajectoryTag = (LogRecord::kTrajectoryFieldNumber << 3) | 2;
  if (payload.size() < 2 || static_cast<unsigned char>(payload[0]) != kTrajectoryTag) return {};
  uint64_t length = 0;
  size_t i = 1;
  for (int shift = 0; i < payload.size() && shift < 64; shift += 7) {
    const auto byte = static_cast<unsigned char>(payload[i++]);
    length |= static_cast<uint64_t>(byte & 0x7fu) << shift;
    if ((byte & 0x80u) == 0) {
      return length == payload.size() - i ? payload.substr(i) : std::string_view();
    }
  }
  return {};
}

}  // namespace

bool TrajectoryLogReader::Next(Trajectory* trajectory) {
  std::string_view payload;
  while (reader_.Next(&payload)) {
    // The common form is parsed straight into the caller's message, reusing its buffers;
    // anything else goes through a full LogRecord parse.
    const std::string_view inner = TrajectoryBytes(payload);
    if (!inner.empty()) {
      if (!trajectory->ParseFromArray(inner.data(), static_cast<int>(inner.size()))) {
        Reject("checksum ok but not a LogRecord");
        continue;
      }
    } else {
      if (!record_.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
        Reject("checksum ok but not a LogRecord");
        continue;
      }
      if (!record_.has_trajectory()) {
        Reject(record_.has_header() ? "a second header" : "empty LogRecord");
        continue;
      }
      trajectory->Swap(record_.mutable_trajectory());
    }
    try {
      Validate(*trajectory);
    } catch (const InputError& e) {
      Reject(e.what());
      continue;
    }
    return true;
  }
  return false;
}

std::string TrajectoryLogReader::Summary() const {
  std::string s = framing_report().Summary();
  if (rejected_ > 0) {
    s += ", " + std::to_string(rejected_) + " records rejected (first: " + first_rejection_ + ")";
  }
  return s;
}

void BeginGridTrajectory(const env::GridMap& map, Trajectory* trajectory) {
  trajectory->Clear();
  GridLayout* layout = trajectory->mutable_layout();
  layout->set_width(map.width);
  layout->set_height(map.height);
  layout->set_cells(env::EncodeCells(map));
  trajectory->add_positions(map.start);
  trajectory->set_outcome(OUTCOME_RUNNING);
}

Outcome ToProtoOutcome(env::Outcome outcome) {
  switch (outcome) {
    case env::Outcome::kRunning:
      return OUTCOME_RUNNING;
    case env::Outcome::kGoal:
      return OUTCOME_GOAL;
    case env::Outcome::kTrap:
      return OUTCOME_TRAP;
    case env::Outcome::kTimeout:
      return OUTCOME_TIMEOUT;
  }
  return OUTCOME_UNSPECIFIED;
}

void LogStats::Add(const Trajectory& t) {
  ++trajectories;
  const int states = StateCount(t);
  const uint64_t n = states > 0 ? static_cast<uint64_t>(states - 1) : 0;
  actions += n;
  switch (t.outcome()) {
    case OUTCOME_GOAL:
      ++goals;
      success_actions += n;
      break;
    case OUTCOME_TRAP:
      ++traps;
      break;
    case OUTCOME_TIMEOUT:
      ++timeouts;
      break;
    default:
      break;
  }
}

double LogStats::success_rate() const {
  return trajectories > 0 ? static_cast<double>(goals) / static_cast<double>(trajectories) : 0.0;
}

double LogStats::mean_actions() const {
  return trajectories > 0 ? static_cast<double>(actions) / static_cast<double>(trajectories) : 0.0;
}

double LogStats::mean_success_actions() const {
  return goals > 0 ? static_cast<double>(success_actions) / static_cast<double>(goals) : 0.0;
}

namespace {

// Each per-action field is empty or has one value per action.
void RequirePerActionFields(const Trajectory& t, int states) {
  const auto require_per_action = [states](int size, const char* what) {
    if (size != 0 && size != states - 1) {
      throw DataError(std::to_string(size) + " " + what + " for " + std::to_string(states) +
                      " states; expected " + std::to_string(states - 1) + " or none");
    }
  };
  require_per_action(t.actions_size(), "actions");
  require_per_action(t.rewards_size(), "rewards");
  require_per_action(t.imitation_rewards_size(), "imitation rewards");
  require_per_action(t.behaviour_log_probs_size(), "behaviour log-probabilities");
}

}  // namespace

void ValidateGridTrajectory(const Trajectory& t, const LogHeader& header) {
  const GridLayout& layout = t.layout();
  if (layout.width() != header.grid_size() || layout.height() != header.grid_size()) {
    throw DataError("layout " + std::to_string(layout.width()) + "x" +
                    std::to_string(layout.height()) + " does not match the header's grid size " +
                    std::to_string(header.grid_size()));
  }
  // Checked on the bytes directly (not through env::DecodeCells): this runs for every record
  // read, and is most of the cost of reading a log beyond parsing.
  const std::string& cells = layout.cells();
  const int num_cells = layout.width() * layout.height();
  if (cells.size() != static_cast<size_t>(num_cells)) {
    throw DataError("layout needs " + std::to_string(num_cells) + " cell bytes, got " +
                    std::to_string(cells.size()));
  }
  constexpr auto kTrap = static_cast<char>(env::CellCode::kTrap);
  constexpr auto kGoal = static_cast<char>(env::CellCode::kGoal);
  static_assert(static_cast<int>(env::CellCode::kGoal) == 2, "codes 0..2 checked as below");
  // Every byte must be 0, 1 or 2: eight at a time, no bit above the low two and not both.
  bool unknown = false;
  size_t at = 0;
  for (; at + 8 <= cells.size(); at += 8) {
    uint64_t w;
    std::memcpy(&w, cells.data() + at, 8);
    unknown |= (w & 0xfcfcfcfcfcfcfcfcull) != 0 || (w & (w >> 1) & 0x0101010101010101ull) != 0;
  }
  for (; at < cells.size(); ++at) unknown |= static_cast<unsigned char>(cells[at]) > 2;
  const char* first_goal = static_cast<const char*>(std::memchr(cells.data(), kGoal, cells.size()));
  const bool one_goal =
      first_goal != nullptr &&
      std::memchr(first_goal + 1, kGoal, cells.size() - (first_goal + 1 - cells.data())) == nullptr;
  if (unknown || !one_goal) {
    env::DecodeCells(layout.width(), layout.height(), cells);  // throws, naming the problem
  }
  const int n = t.positions_size();
  if (n < 1) throw DataError("trajectory has no states");
  if (header.max_actions() > 0 && n > header.max_actions() + 2) {
    throw DataError("trajectory has " + std::to_string(n) + " states, more than " +
                    std::to_string(header.max_actions()) + " actions allow");
  }
  for (int i = 0; i < n; ++i) {
    const int cell = t.positions(i);
    if (cell < 0 || cell >= num_cells) {
      throw DataError("state " + std::to_string(i) + ": position " + std::to_string(cell) +
                      " is outside the grid");
    }
    if (cells[cell] == kTrap) {
      throw DataError("state " + std::to_string(i) + ": position " + std::to_string(cell) +
                      " is on a trap");
    }
    if (cells[cell] == kGoal && i != n - 1) {
      throw DataError("state " + std::to_string(i) + " is on the goal but is not the last");
    }
  }
  // Consecutive states are one move of the header's style apart. A trap ends the episode with
  // the agent where it was, and so does the action past the limit (a timeout, which is not
  // carried out: env/environment.h), so the last state may repeat the one before.
  const std::span<const env::Move> moves = env::Moves(env::ParseMoveStyle(header.move_style()));
  const int width = layout.width();
  for (int i = 1; i < n; ++i) {
    const int from = t.positions(i - 1), to = t.positions(i);
    const env::Move delta{to / width - from / width, to % width - from % width};
    if (delta == env::Move{0, 0} && i == n - 1 &&
        (t.outcome() == OUTCOME_TRAP || t.outcome() == OUTCOME_TIMEOUT)) {
      continue;
    }
    if (std::find(moves.begin(), moves.end(), delta) == moves.end()) {
      throw DataError("state " + std::to_string(i) + ": a move of (" + std::to_string(delta.drow) +
                      ", " + std::to_string(delta.dcol) + ") rows/columns is not a " +
                      header.move_style() + " move");
    }
  }
  if (t.outcome() == OUTCOME_GOAL && cells[t.positions(n - 1)] != kGoal) {
    throw DataError("outcome is goal but the last state is not on the goal");
  }
  RequirePerActionFields(t, n);
}

void ValidateDoomTrajectory(const Trajectory& t, const LogHeader& header,
                            const env::ObservationCodec& states) {
  int n = 0;
  try {
    n = states.Check(StateRecordOf(t));
  } catch (const InputError& e) {
    throw DataError(e.what());
  }
  if (header.max_actions() > 0 && n > header.max_actions() + 1) {
    throw DataError("trajectory has " + std::to_string(n) + " states, more than " +
                    std::to_string(header.max_actions()) + " actions allow");
  }
  if (t.outcome() == OUTCOME_TRAP) throw DataError("outcome trap: doom-myway has no traps");
  if (t.outcome() == OUTCOME_GOAL) {
    const float* last = t.poses().data() + 3 * (n - 1);
    if (!env::doom::MyWayHome().TouchesVest(Eigen::Vector2d(last[0], last[1]))) {
      throw DataError("outcome is goal but the last pose does not touch the vest");
    }
  }
  RequirePerActionFields(t, n);
}

}  // namespace rilo::trajlog
