// Checkpoint files of a run folder: <prefix>-<counter, 10 digits>.pt, so that names sort by
// counter. The learner's are ckpt-<version>.pt, the discriminator's disc-<D updates>.pt.
// Thread safety: pure functions over the file system.
#ifndef RILO_RUNNER_CHECKPOINT_FILES_H_
#define RILO_RUNNER_CHECKPOINT_FILES_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rilo::runner {

// The checkpoints with `prefix` in `dir`, newest first (none when `dir` does not exist).
std::vector<std::filesystem::path> CheckpointFiles(const std::filesystem::path& dir,
                                                   const std::string& prefix);
std::string CheckpointFileName(const std::string& prefix, int64_t counter);
// Deletes all but the newest `keep` checkpoints with `prefix`.
void PruneCheckpointFiles(const std::filesystem::path& dir, const std::string& prefix, int keep);

}  // namespace rilo::runner

#endif  // RILO_RUNNER_CHECKPOINT_FILES_H_
