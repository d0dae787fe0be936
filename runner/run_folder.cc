#include "runner/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/text_format.h>

#include "common/error.h"
#include "common/file_util.h"
#include "runner/train_config.h"

namespace rilo::runner {
namespace fs = std::filesystem;
namespace {

// Folders that role processes other than the learner write from their start: not a run by
// themselves (they may start before the learner), but part of one.
constexpr const char* kRoleFolders[] = {"logs", "discriminator", "records", "status"};

bool IsRunFile(const std::string& name) {
  return name == "config.pbtxt" || name == "metrics.csv" || name == "policy.pb" ||
         name == "checkpoints" || name.rfind("events.out.tfevents.", 0) == 0;
}

std::string FieldText(const TrainConfig& c, const google::protobuf::FieldDescriptor* field) {
  std::string out;
  google::protobuf::TextFormat::PrintFieldValueToString(c, field, -1, &out);
  return out;
}

}  // namespace

RunFolderLock::RunFolderLock(const std::string& dir, const std::string& lock_name) {
  std::error_code error;
  if (fs::exists(dir, error) && !fs::is_directory(dir, error)) {
    throw InputError(dir + " is a file, not a run folder");
  }
  fs::create_directories(dir, error);
  if (error) throw IoError("cannot create the run folder " + dir + ": " + error.message());
  const std::string path = (fs::path(dir) / lock_name).string();
  fd_ = OpenOrThrow(path, O_RDWR | O_CREAT | O_CLOEXEC);
  if (::flock(fd_.get(), LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) throw IoError(ErrnoMessage("cannot lock", path, errno));
    char pid[32] = {};
    const ssize_t n = ::pread(fd_.get(), pid, sizeof pid - 1, 0);
    std::string holder = n > 0 ? std::string(pid, static_cast<size_t>(n)) : "unknown";
    holder.erase(std::remove(holder.begin(), holder.end(), '\n'), holder.end());
    throw InputError(
        dir + " is in use by another rilo " +
        (lock_name == "run.lock" ? std::string("run") : "process (" + lock_name + ")") + " (pid " +
        holder + "); wait for it to end or stop it (one writer per run folder)");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_.get(), 0) != 0) throw IoError(ErrnoMessage("cannot write", path, errno));
  if (::pwrite(fd_.get(), pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    throw IoError(ErrnoMessage("cannot write", path, errno));
  }
}

std::vector<std::string> RunFiles(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code error;
  if (!fs::is_directory(dir, error)) return out;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (IsRunFile(name)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void RemoveRunFiles(const std::string& dir) {
  std::vector<std::string> names = RunFiles(dir);
  // The old run's role folders go with it; a folder without a run keeps those of role
  // processes that started before the learner.
  if (!names.empty()) names.insert(names.end(), std::begin(kRoleFolders), std::end(kRoleFolders));
  for (const std::string& name : names) {
    std::error_code error;
    fs::remove_all(fs::path(dir) / name, error);
    if (error)
      throw IoError("cannot remove " + (fs::path(dir) / name).string() + ": " + error.message());
  }
}

const std::vector<std::string>& ResumableFields() {
  static const std::vector<std::string> fields = [] {
    std::vector<std::string> names;
    const google::protobuf::Descriptor* descriptor = TrainConfig::descriptor();
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const google::protobuf::FieldDescriptor* field = descriptor->field(i);
      if (field->options().GetExtension(rilo::resumable)) names.push_back(field->name());
    }
    return names;
  }();
  return fields;
}

std::string ResumableFieldList() {
  std::string out;
  for (const std::string& f : ResumableFields()) out += (out.empty() ? "" : ", ") + f;
  return out;
}

void CheckResumeChanges(const TrainConfig& stored, const TrainConfig& requested) {
  const google::protobuf::Descriptor* descriptor = TrainConfig::descriptor();
  const std::vector<std::string>& resumable = ResumableFields();
  std::string differences;
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const google::protobuf::FieldDescriptor* field = descriptor->field(i);
    if (std::find(resumable.begin(), resumable.end(), field->name()) != resumable.end()) continue;
    std::string was = FieldText(stored, field), now = FieldText(requested, field);
    if (field->name() == "demos") {
      was = AbsoluteDemosPath(stored.demos());
      now = AbsoluteDemosPath(requested.demos());
    }
    if (was == now) continue;
    differences += (differences.empty() ? "" : "; ") + field->name() + ": the run has " +
                   (was.empty() ? "\"\"" : was) + ", asked " + (now.empty() ? "\"\"" : now);
  }
  if (!differences.empty()) {
    throw InputError("--resume cannot change what the run is (" + differences +
                     "); a resume may change only: " + ResumableFieldList() +
                     ". Start a new run (--out) for the others");
  }
}

std::string AbsoluteDemosPath(const std::string& demos) {
  if (demos.empty()) return demos;
  return fs::absolute(demos).lexically_normal().string();
}

TrainConfig StoredTrainConfig(const std::string& out) {
  const fs::path path = fs::path(out) / "config.pbtxt";
  if (!fs::exists(path)) throw InputError(out + " holds no run to resume (no config.pbtxt)");
  TrainConfig config;
  MergeTrainConfigFile(path.string(), &config);
  return config;
}

namespace {

bool Exists(const std::string& path) {
  std::error_code ignored;
  return fs::exists(path, ignored);
}

}  // namespace

RunFolderSession::RunFolderSession(const std::string& out, const TrainConfig& config, bool resume,
                                   bool overwrite)
    : out_(out), resume_(resume), made_folder_(!Exists(out)), lock_(out) {
  if (resume_) {
    CheckResumeChanges(StoredTrainConfig(out_), config);
  } else if (const std::vector<std::string> files = RunFiles(out_); !files.empty() && !overwrite) {
    std::string names;
    for (const std::string& f : files) names += (names.empty() ? "" : ", ") + f;
    throw InputError(out_ + " already holds run files (" + names +
                     "); resume it (--resume) or start over with --force, which deletes them");
  }
}

RunFolderSession::~RunFolderSession() {
  // A folder this session made goes again if the run never started: nothing half-made stays.
  std::error_code ignored;
  if (made_folder_ && !committed_) fs::remove_all(out_, ignored);
}

void RunFolderSession::ClearOldRun() {
  if (!resume_) RemoveRunFiles(out_);
}

void RunFolderSession::Commit(const TrainConfig& config) {
  fs::create_directories(fs::path(out_) / "checkpoints");
  WriteFileAtomically((fs::path(out_) / "config.pbtxt").string(), FormatTrainConfig(config));
  committed_ = true;
}

}  // namespace rilo::runner
