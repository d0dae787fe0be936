// A service's message counters as metrics columns (metrics.csv and TensorBoard): each row gets
// what each counter added since the row before, so the rows of a run sum to its totals, across
// resumes too (a resumed process starts its counters at zero). The names are fixed when the
// metrics file is opened; the counters are bound once the service exists.
// Thread safety: Append on one thread (the one that writes the rows).
#ifndef RILO_RUNNER_COUNTER_COLUMNS_H_
#define RILO_RUNNER_COUNTER_COLUMNS_H_

#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rilo::runner {

class CounterColumns {
 public:
  // `names` of the counters, in column order; each column is "msgs_NAME".
  explicit CounterColumns(std::vector<std::string> names) : names_(std::move(names)) {}

  std::vector<std::string> columns() const {
    std::vector<std::string> columns;
    for (const std::string& name : names_) columns.push_back("msgs_" + name);
    return columns;
  }

  // The counters, one per name, in the same order; they must outlive this object.
  void Bind(std::vector<const std::atomic<uint64_t>*> counters) {
    counters_ = std::move(counters);
    last_.assign(counters_.size(), 0);
  }

  // One value per column: the change since the last call (0 before Bind: nothing counted yet).
  void Append(std::vector<double>* row) {
    if (counters_.size() != names_.size()) {
      row->insert(row->end(), names_.size(), 0.0);
      return;
    }
    for (size_t i = 0; i < counters_.size(); ++i) {
      const uint64_t now = counters_[i]->load();
      row->push_back(static_cast<double>(now - last_[i]));
      last_[i] = now;
    }
  }

 private:
  std::vector<std::string> names_;
  std::vector<const std::atomic<uint64_t>*> counters_;
  std::vector<uint64_t> last_;
};

}  // namespace rilo::runner

#endif  // RILO_RUNNER_COUNTER_COLUMNS_H_
