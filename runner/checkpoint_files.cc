#include "runner/checkpoint_files.h"

#include <algorithm>
#include <cstdio>
#include <functional>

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

}  // namespace rilo::runner
