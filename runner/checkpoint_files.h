// Checkpoint files of a run folder: <prefix>-<counter, 10 digits>.pt, so that names sort by
// counter. The learner's are ckpt-<version>.pt, the discriminator's disc-<D updates>.pt. Each
// is a checked file (common/checked_file.h): a LibTorch archive framed with checksums, so a
// damaged one is found on load and the one before it is used.
// Thread safety: pure functions over the file system.
#ifndef RILO_RUNNER_CHECKPOINT_FILES_H_
#define RILO_RUNNER_CHECKPOINT_FILES_H_

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rilo::runner {

// The checkpoints with `prefix` in `dir`, newest first (none when `dir` does not exist).
std::vector<std::filesystem::path> CheckpointFiles(const std::filesystem::path& dir,
                                                   const std::string& prefix);
std::string CheckpointFileName(const std::string& prefix, int64_t counter);
// Deletes all but the newest `keep` checkpoints with `prefix`.
void PruneCheckpointFiles(const std::filesystem::path& dir, const std::string& prefix, int keep);

// Writes a checkpoint atomically, framed with checksums. Throws IoError.
void WriteCheckpointFile(const std::filesystem::path& path, const std::string& archive);

// Loads the newest checkpoint with `prefix` that is whole and that `load` accepts (`load` gets
// the verified archive and throws InputError to refuse it); each refused one is reported on
// `warnings` with the reason. Returns the path loaded, or an empty path when none loaded (or
// there were none). Checkpoints from before the framing (bare LibTorch archives) still load.
std::filesystem::path LoadNewestCheckpoint(const std::filesystem::path& dir,
                                           const std::string& prefix,
                                           const std::function<void(const std::string&)>& load,
                                           std::FILE* warnings);

// Removes the temporary files that writers of `prefix` checkpoints killed mid-write left in
// `dir` (<name>.tmp.<pid>, common/file_util.h WriteFileAtomically) whose pid is gone; a live
// writer's are kept. Returns how many went; problems are reported on `warnings`.
int RemoveAbandonedTempFiles(const std::filesystem::path& dir, const std::string& prefix,
                             std::FILE* warnings);

// What a resume does with a role's checkpoints: RemoveAbandonedTempFiles, LoadNewestCheckpoint,
// and a DataError naming
// `dir` and `role` when checkpoints with `prefix` exist but none loads. Returns the path
// loaded, or an empty path when there are none (a role may have written none yet).
std::filesystem::path RestoreNewestCheckpoint(const std::filesystem::path& dir,
                                              const std::string& prefix, const std::string& role,
                                              const std::function<void(const std::string&)>& load,
                                              std::FILE* warnings);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_CHECKPOINT_FILES_H_
