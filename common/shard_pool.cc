#include "common/shard_pool.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "common/check.h"
#include "common/thread_name.h"

namespace rilo {

ShardPool::ShardPool(int shards, const std::string& name)
    : shards_(shards), failures_(static_cast<size_t>(shards)) {
  RILO_CHECK(shards >= 1) << "a shard pool needs at least one shard, got " << shards;
  helpers_.reserve(static_cast<size_t>(shards - 1));
  for (int s = 1; s < shards; ++s) {
    helpers_.emplace_back([this, s, name] {
      NameThisThread(name + "-" + std::to_string(s));
      Helper(s);
    });
  }
}

ShardPool::~ShardPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ShardPool::Helper(int shard) {
  long seen = 0;
  while (true) {
    const std::function<void(int)>* task = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
    }
    std::exception_ptr failure;
    try {
      (*task)(shard);
    } catch (...) {
      failure = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      failures_[static_cast<size_t>(shard)] = failure;
      --pending_;
    }
    done_.notify_one();
  }
}

void ShardPool::Run(const std::function<void(int)>& fn) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &fn;
    pending_ = shards_ - 1;
    ++generation_;
  }
  wake_.notify_all();
  std::exception_ptr own;
  try {
    fn(0);
  } catch (...) {
    own = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  task_ = nullptr;
  failures_[0] = own;
  for (std::exception_ptr& f : failures_) {
    if (f) {
      std::exception_ptr first = f;
      for (std::exception_ptr& g : failures_) g = nullptr;
      std::rethrow_exception(first);
    }
  }
}

void ShardPool::RunQueue(int items, const std::function<void(int)>& fn) {
  RILO_CHECK(items >= 0) << "items " << items;
  std::atomic<int> next{0};
  std::vector<std::exception_ptr> failures(static_cast<size_t>(items));
  Run([&](int) {
    for (int item = next.fetch_add(1); item < items; item = next.fetch_add(1)) {
      try {
        fn(item);
      } catch (...) {
        failures[static_cast<size_t>(item)] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& f : failures) {
    if (f) std::rethrow_exception(f);
  }
}

std::vector<int64_t> ShardColumns(const std::vector<int64_t>& lengths, int shards) {
  RILO_CHECK(shards >= 1) << "shards " << shards;
  const auto n = static_cast<int64_t>(lengths.size());
  const int64_t used = std::min<int64_t>(shards, n);
  std::vector<int64_t> prefix(static_cast<size_t>(n) + 1, 0);
  for (int64_t i = 0; i < n; ++i) {
    prefix[static_cast<size_t>(i) + 1] =
        prefix[static_cast<size_t>(i)] + lengths[static_cast<size_t>(i)];
  }
  std::vector<int64_t> bounds = {0};
  for (int64_t k = 1; k < used; ++k) {
    const double target =
        static_cast<double>(prefix.back()) * static_cast<double>(k) / static_cast<double>(used);
    // The boundary closest to the target that leaves every run at least one episode.
    int64_t best = bounds.back() + 1;
    for (int64_t j = best; j <= n - (used - k); ++j) {
      if (std::abs(static_cast<double>(prefix[static_cast<size_t>(j)]) - target) <
          std::abs(static_cast<double>(prefix[static_cast<size_t>(best)]) - target)) {
        best = j;
      }
    }
    bounds.push_back(best);
  }
  if (n > 0) bounds.push_back(n);
  return bounds;
}

}  // namespace rilo
