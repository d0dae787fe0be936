#include "runner/checkpoint_files.h"

#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <functional>
#include <string_view>

#include "common/checked_file.h"
#include "common/error.h"

namespace rilo::runner {
namespace fs = std::filesystem;

std::vector<fs::path> CheckpointFiles(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix + "-", 0) == 0 && entry.path().extension() == ".pt") {
      out.push_back(entry.path());
    }
  }
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

std::string CheckpointFileName(const std::string& prefix, int64_t counter) {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%010lld", static_cast<long long>(counter));
  return prefix + "-" + digits + ".pt";
}

void PruneCheckpointFiles(const fs::path& dir, const std::string& prefix, int keep) {
  const std::vector<fs::path> all = CheckpointFiles(dir, prefix);
  for (size_t i = static_cast<size_t>(std::max(keep, 0)); i < all.size(); ++i) fs::remove(all[i]);
}

void WriteCheckpointFile(const fs::path& path, const std::string& archive) {
  WriteCheckedFileAtomically(path.string(), archive);
}

fs::path LoadNewestCheckpoint(const fs::path& dir, const std::string& prefix,
                              const std::function<void(const std::string&)>& load,
                              std::FILE* warnings) {
  // LibTorch archives are zip files: what rilo wrote before checkpoints were framed.
  auto bare_archive = [](std::string_view b) {
    return b.substr(0, 4) == std::string_view("PK\x03\x04", 4);
  };
  for (const fs::path& path : CheckpointFiles(dir, prefix)) {
    try {
      load(ReadCheckedFile(path.string(), bare_archive));
      return path;
    } catch (const InputError& e) {
      std::fprintf(warnings, "rilo: warning: checkpoint %s is damaged (%s); trying an older one\n",
                   path.c_str(), e.what());
    } catch (const IoError& e) {
      std::fprintf(warnings,
                   "rilo: warning: checkpoint %s cannot be read (%s); trying an older "
                   "one\n",
                   path.c_str(), e.what());
    }
  }
  return {};
}

int RemoveAbandonedTempFiles(const fs::path& dir, const std::string& prefix, std::FILE* warnings) {
  int removed = 0;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const size_t tmp = name.rfind(".tmp.");
    if (name.rfind(prefix + "-", 0) != 0 || tmp == std::string::npos) continue;
    const std::string pid = name.substr(tmp + 5);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno != ESRCH) continue;
    std::error_code remove_error;
    if (fs::remove(entry.path(), remove_error)) {
      ++removed;
    } else if (remove_error) {
      std::fprintf(warnings, "rilo: warning: cannot remove %s: %s\n", entry.path().c_str(),
                   remove_error.message().c_str());
    }
  }
  if (removed > 0) {
    std::fprintf(warnings,
                 "rilo: removed %d half-written checkpoint file(s) of a killed writer in %s\n",
                 removed, dir.c_str());
  }
  return removed;
}

fs::path RestoreNewestCheckpoint(const fs::path& dir, const std::string& prefix,
                                 const std::string& role,
                                 const std::function<void(const std::string&)>& load,
                                 std::FILE* warnings) {
  RemoveAbandonedTempFiles(dir, prefix, warnings);
  const size_t count = CheckpointFiles(dir, prefix).size();
  fs::path loaded = LoadNewestCheckpoint(dir, prefix, load, warnings);
  if (loaded.empty() && count > 0) {
    throw DataError(dir.string() + " has " + std::to_string(count) + " " + role +
                    " checkpoint(s) (" + prefix + "-*.pt) and none of them loads; cannot resume");
  }
  return loaded;
}

}  // namespace rilo::runner
