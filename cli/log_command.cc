// rilo log stat | cat | repair: inspect and salvage trajectory logs. Both read in tolerant mode by
// default, so a damaged log still shows what survives, and report what was dropped; --strict makes
// any damage an error.
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/number_flags.h"
#include "cli/output_file.h"
#include "common/error.h"
#include "common/progress.h"
#include "env/grid_config.h"
#include "env/grid_map.h"
#include "env/move_style.h"
#include "env/planner.h"
#include "trajectory_log/trajectory_log.h"

namespace rilo::cli {
namespace {

struct LogFlags {
  std::string file;
  bool strict = false;
  bool json = false;
  uint64_t limit = 0;
};

// Logs at least this large get a progress display in log stat.
constexpr uintmax_t kProgressBytes = uintmax_t{64} << 20;

RecordReaderOptions ReaderOptions(const LogFlags& flags) {
  RecordReaderOptions options;
  options.mode = flags.strict ? ReadMode::kStrict : ReadMode::kTolerant;
  return options;
}

std::string FormatTime(int64_t unix_ms) {
  const std::time_t t = static_cast<std::time_t>(unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// Prints what a tolerant read dropped, on stderr.
void ReportDamage(const trajlog::TrajectoryLogReader& reader) {
  if (reader.clean()) return;
  std::fprintf(stderr, "rilo: warning: %s: %s\n", reader.source_name().c_str(),
               reader.Summary().c_str());
  for (const ReadProblem& p : reader.framing_report().problems) {
    std::fprintf(stderr, "rilo: warning:   %s\n", p.Describe().c_str());
  }
}

void RunStat(const LogFlags& flags) {
  auto reader = trajlog::TrajectoryLogReader::OpenFile(flags.file, ReaderOptions(flags));
  const LogHeader& h = reader.header();
  std::printf("file:        %s\n", flags.file.c_str());
  std::printf("schema:      %d\n", static_cast<int>(h.schema_version()));
  const bool grid = h.env() != "doom-myway";
  std::string settings;
  if (!h.start_cells().empty()) settings += ", " + h.start_cells() + " start cells";
  if (!h.wall_rule().empty()) settings += ", wall rule " + h.wall_rule();
  if (grid) {
    std::printf("env:         %s, %dx%d, %d actions allowed%s\n", h.env().c_str(), h.grid_size(),
                h.grid_size(), h.max_actions(), settings.c_str());
  } else {
    std::printf("env:         %s, %s spawn, %d actions allowed (%d tics, %d per action)\n",
                h.env().c_str(), h.doom().spawn().c_str(), h.max_actions(), h.doom().timeout_tics(),
                h.doom().action_repeat());
  }
  std::printf("move style:  %s\n", h.move_style().c_str());
  std::printf("producer:    %s (seed %llu)\n", h.producer().c_str(),
              static_cast<unsigned long long>(h.seed()));
  std::printf("created:     %s\n", FormatTime(h.created_unix_ms()).c_str());

  // The planner's optimum on the same maps tells how far from the best each episode was.
  // Under the rules the log's maps were drawn by: a log without a wall rule is from before
  // the setting, when only the landing counted.
  env::GridConfig rules_of_log;
  if (grid) {
    rules_of_log.kind = env::ParseGridKind(h.env());
    rules_of_log.moves = env::ParseMoveStyle(h.move_style());
    rules_of_log.wall_rule = env::ParseStoredWallRule(h.wall_rule());
  }
  const env::MoveRules rules = env::MoveRulesOf(rules_of_log);
  trajlog::LogStats stats;
  uint64_t optimal_on_success = 0;
  Trajectory t;
  env::DistanceField distances;
  std::error_code size_error;
  // Big logs take a while (a planner search per successful episode): show progress by bytes.
  const auto size = std::filesystem::file_size(flags.file, size_error);
  std::unique_ptr<ProgressReporter> progress;
  if (!size_error && size >= kProgressBytes) {
    progress = std::make_unique<ProgressReporter>("log stat", size, "bytes");
  }
  while (reader.Next(&t)) {
    if (progress) progress->Update(reader.record_offset());
    stats.Add(t);
    if (grid && t.outcome() == OUTCOME_GOAL) {
      env::GridMap map =
          env::DecodeCells(t.layout().width(), t.layout().height(), t.layout().cells());
      env::ComputeDistances(map, rules, &distances);
      optimal_on_success += distances.At(t.positions(0));
    }
  }
  if (progress) progress->Finish(size);
  std::printf("records:     %llu (1 header + %llu trajectories)\n",
              static_cast<unsigned long long>(reader.framing_report().records),
              static_cast<unsigned long long>(stats.trajectories));
  if (h.requested_trajectories() > 0) {
    const bool whole = stats.trajectories + reader.rejected_records() >= h.requested_trajectories();
    std::printf("complete:    %s (%llu of %llu requested trajectories)\n",
                whole ? "yes" : "no, partial: its producer was interrupted or crashed",
                static_cast<unsigned long long>(stats.trajectories),
                static_cast<unsigned long long>(h.requested_trajectories()));
  }
  std::printf("outcomes:    goal %llu, trap %llu, timeout %llu\n",
              static_cast<unsigned long long>(stats.goals),
              static_cast<unsigned long long>(stats.traps),
              static_cast<unsigned long long>(stats.timeouts));
  std::printf("success:     %.4f\n", stats.success_rate());
  std::printf("mean length: %.2f actions (%.2f on success)\n", stats.mean_actions(),
              stats.mean_success_actions());
  if (grid && stats.goals > 0) {
    const double optimal =
        static_cast<double>(optimal_on_success) / static_cast<double>(stats.goals);
    std::printf("optimum:     %.2f actions on the same maps (planner, %s); ratio %.3f\n", optimal,
                h.move_style().c_str(), optimal > 0 ? stats.mean_success_actions() / optimal : 0.0);
  }
  std::printf("damage:      %s\n", reader.clean() ? "none" : reader.Summary().c_str());
  ReportDamage(reader);
}

void RunCat(const LogFlags& flags) {
  auto reader = trajlog::TrajectoryLogReader::OpenFile(flags.file, ReaderOptions(flags));
  google::protobuf::util::JsonPrintOptions json;
  json.preserve_proto_field_names = true;
  std::string line;
  LogRecord record;
  *record.mutable_header() = reader.header();
  uint64_t printed = 0;
  auto print = [&] {
    line.clear();
    if (flags.json) {
      if (!google::protobuf::util::MessageToJsonString(record, &line, json).ok()) {
        throw InputError("cannot print record as JSON");
      }
    } else {
      line = record.ShortDebugString();
    }
    std::printf("%s\n", line.c_str());
    ++printed;
  };
  print();
  Trajectory t;
  while ((flags.limit == 0 || printed <= flags.limit) && reader.Next(&t)) {
    record.mutable_trajectory()->Swap(&t);
    print();
  }
  ReportDamage(reader);
}

struct RepairFlags {
  std::string in;
  std::string out;
  bool force = false;
};

// Salvage: every whole, valid record of a damaged log into a new log with the same header.
void RunRepair(const RepairFlags& flags) {
  RecordReaderOptions options;
  options.mode = ReadMode::kTolerant;
  auto reader = trajlog::TrajectoryLogReader::OpenFile(flags.in, options);
  const RemoveOnFailure cleanup(flags.out);
  RecordWriterOptions writer_options;
  writer_options.overwrite = flags.force;
  trajlog::TrajectoryLogWriter writer(flags.out, reader.header(), writer_options);
  Trajectory t;
  uint64_t kept = 0;
  while (reader.Next(&t)) {
    writer.Append(t);
    ++kept;
  }
  writer.Close();
  std::printf("wrote %s: header + %llu trajectories from %s\n", flags.out.c_str(),
              static_cast<unsigned long long>(kept), flags.in.c_str());
  std::printf("dropped:     %s\n", reader.clean() ? "nothing" : reader.Summary().c_str());
  ReportDamage(reader);
}

void AddFileFlags(CLI::App* cmd, LogFlags* flags) {
  cmd->add_option("file", flags->file, "trajectory log")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--strict", flags->strict, "fail on any damage instead of skipping it");
}

}  // namespace

void AddLogCommand(CLI::App& app) {
  CLI::App* log = app.add_subcommand("log", "inspect trajectory logs");
  log->require_subcommand(1);

  auto stat_flags = std::make_shared<LogFlags>();
  CLI::App* stat = log->add_subcommand("stat", "header, record count, success rate, lengths");
  AddFileFlags(stat, stat_flags.get());
  stat->callback([stat_flags] { RunStat(*stat_flags); });

  auto cat_flags = std::make_shared<LogFlags>();
  CLI::App* cat = log->add_subcommand("cat", "print the records, one per line");
  AddFileFlags(cat, cat_flags.get());
  cat->add_flag("--json", cat_flags->json, "one JSON object per record (proto3 JSON mapping)");
  cat->add_option("--limit", cat_flags->limit, "stop after this many trajectories (0: all)")
      ->check(UnsignedIn(0, UINT64_MAX))
      ->capture_default_str();
  cat->callback([cat_flags] { RunCat(*cat_flags); });

  auto repair_flags = std::make_shared<RepairFlags>();
  CLI::App* repair =
      log->add_subcommand("repair", "write the whole, valid records of a damaged log to a new log");
  repair->add_option("in", repair_flags->in, "damaged trajectory log")
      ->required()
      ->check(CLI::ExistingFile);
  repair->add_option("out", repair_flags->out, "log to create")->required();
  repair->add_flag("--force", repair_flags->force, "replace OUT if it exists");
  repair->callback([repair_flags] { RunRepair(*repair_flags); });
}

}  // namespace rilo::cli
