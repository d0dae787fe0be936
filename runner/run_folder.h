// The rules of a run folder (see training_run.h for what it holds):
// - one writer: a run holds an exclusive flock on <dir>/run.lock for as long as it runs, and
//   a second run in the same folder is refused with the pid of the first;
// - a new run starts only in a folder without run files, unless told to start over, which
//   removes them all (checkpoints, metrics, TensorBoard events, the policy, the config);
// - a resume may change only the fields ResumableFields() lists (the budget, the ends of the
//   schedules, checkpoint cadence, how many actors act); every other field defines the run.
// Thread safety: RunFolderLock is owned by one thread; the functions are pure over the file
// system.
#ifndef RILO_RUNNER_RUN_FOLDER_H_
#define RILO_RUNNER_RUN_FOLDER_H_

#include <string>
#include <vector>

#include "common/file_util.h"
#include "rilo/train_config.pb.h"

namespace rilo::runner {

class RunFolderLock {
 public:
  // Creates `dir` if needed and takes its lock. Throws InputError naming the pid of the run
  // that holds it, IoError when the folder cannot be made or written.
  explicit RunFolderLock(const std::string& dir);
  RunFolderLock(RunFolderLock&&) = default;
  RunFolderLock& operator=(RunFolderLock&&) = default;
  // Releases the lock (the lock file stays; a lock dies with its descriptor, also on a crash).
  ~RunFolderLock() = default;

 private:
  UniqueFd fd_;
};

// The run files in `dir` (names relative to it), none when `dir` is empty or missing.
std::vector<std::string> RunFiles(const std::string& dir);

// Removes every run file of `dir` (a start over with --force).
void RemoveRunFiles(const std::string& dir);

// The TrainConfig fields a resume may change (those marked (resumable) in the proto), and the
// same as one comma-separated line.
const std::vector<std::string>& ResumableFields();
std::string ResumableFieldList();

// Throws InputError naming every field outside ResumableFields() whose value differs between
// the stored config and the requested one, with both values.
void CheckResumeChanges(const TrainConfig& stored, const TrainConfig& requested);

// `demos` as an absolute, normal path (empty stays empty), so that a run resumes from any
// working directory.
std::string AbsoluteDemosPath(const std::string& demos);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_RUN_FOLDER_H_
