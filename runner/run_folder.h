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

// For a resume: the config stored in the run folder. Throws InputError when there is none.
TrainConfig StoredTrainConfig(const std::string& out);

class RunFolderLock {
 public:
  // Creates `dir` if needed and takes its lock, the file `lock_name` in it: run.lock for the
  // learner (the run's writer), discriminator.lock for a discriminator process (the writer of
  // its checkpoints). Throws InputError naming the pid of the process that holds it, IoError
  // when the folder cannot be made or written.
  explicit RunFolderLock(const std::string& dir, const std::string& lock_name = "run.lock");
  RunFolderLock(RunFolderLock&&) = default;
  RunFolderLock& operator=(RunFolderLock&&) = default;
  // Releases the lock (the lock file stays; a lock dies with its descriptor, also on a crash).
  ~RunFolderLock() = default;

 private:
  UniqueFd fd_;
};

// The run files in `dir` (names relative to it), none when `dir` is empty or missing.
std::vector<std::string> RunFiles(const std::string& dir);

// Removes every run file of `dir`, and its logs/ and discriminator/ when there was a run (a
// start over with --force). Those alone are no run: role processes started before the learner
// write there.
void RemoveRunFiles(const std::string& dir);

// The learner's hold on its run folder for one session of a run (rilo train, rilo learner):
// the lock, the checks that a new run finds no old one (unless told to start over) and that a
// resume changes only resumable fields, and, if the session fails before Commit, the removal
// of a folder it made. Thread safety: one thread.
class RunFolderSession {
 public:
  // Throws InputError for a folder in use, an old run without `overwrite`, a refused resume.
  RunFolderSession(const std::string& out, const TrainConfig& config, bool resume, bool overwrite);
  ~RunFolderSession();
  RunFolderSession(const RunFolderSession&) = delete;
  RunFolderSession& operator=(const RunFolderSession&) = delete;

  // A fresh run: removes the old run's files (what --force asked for). Nothing for a resume.
  void ClearOldRun();
  // The run exists from here: makes checkpoints/ and writes config.pbtxt (atomically).
  void Commit(const TrainConfig& config);

 private:
  std::string out_;
  bool resume_;
  bool made_folder_;
  bool committed_ = false;
  RunFolderLock lock_;
};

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
