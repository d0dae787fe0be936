#include "runner/checkpoint_files.h"

#include <algorithm>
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

fs::path RestoreNewestCheckpoint(const fs::path& dir, const std::string& prefix,
                                 const std::string& role,
                                 const std::function<void(const std::string&)>& load,
                                 std::FILE* warnings) {
  const size_t count = CheckpointFiles(dir, prefix).size();
  fs::path loaded = LoadNewestCheckpoint(dir, prefix, load, warnings);
  if (loaded.empty() && count > 0) {
    throw DataError(dir.string() + " has " + std::to_string(count) + " " + role +
                    " checkpoint(s) (" + prefix + "-*.pt) and none of them loads; cannot resume");
  }
  return loaded;
}

}  // namespace rilo::runner
