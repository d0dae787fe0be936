// A fork-join pool for data-parallel updates (the learner's and the discriminator's): Run(fn)
// calls fn(0) on the caller's thread and fn(1) ... fn(shards - 1) on helper threads, one each,
// and returns when all have returned. The helpers live as long as the pool, so an update starts no
// thread. An exception thrown by any shard is rethrown by Run (the first one, by shard index) after
// every shard has finished; the pool stays usable.
// Thread safety: Run is called by one thread at a time (the role's).
#ifndef RILO_COMMON_SHARD_POOL_H_
#define RILO_COMMON_SHARD_POOL_H_

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rilo {

// The most shards a pool is asked for by a role's settings (learner and discriminator threads):
// beyond the cores of any machine here, and each shard holds a copy of the network.
inline constexpr int kMaxShards = 16;

class ShardPool {
 public:
  // shards >= 1; shards - 1 helper threads are started, named `name`-1, `name`-2, ...
  explicit ShardPool(int shards, const std::string& name = "rilo-shard");
  ~ShardPool();
  ShardPool(const ShardPool&) = delete;
  ShardPool& operator=(const ShardPool&) = delete;

  void Run(const std::function<void(int shard)>& fn);
  // Calls fn(0) ... fn(items - 1), each once, on whichever of the pool's threads (the caller's
  // included) is free next, and returns when all have returned: a thread that shares its core
  // with other work takes fewer items. Which thread runs an item is not fixed; an item's
  // exception is rethrown (the first one, by item index) after every item has run.
  void RunQueue(int items, const std::function<void(int item)>& fn);
  int shards() const { return shards_; }

 private:
  void Helper(int shard);

  const int shards_;
  std::mutex mutex_;
  std::condition_variable wake_;  // helpers wait here for a new generation or stop
  std::condition_variable done_;  // Run waits here for the helpers of its generation
  const std::function<void(int)>* task_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> failures_;
  std::vector<std::thread> helpers_;
};

// Splits episodes of `lengths` states, in order, into at most `shards` non-empty runs of
// about equal state counts: returns the run boundaries b_0 = 0 < b_1 < ... < b_k = n (run i
// is episodes [b_i, b_i+1)), k = min(shards, n).
std::vector<int64_t> ShardColumns(const std::vector<int64_t>& lengths, int shards);

}  // namespace rilo

#endif  // RILO_COMMON_SHARD_POOL_H_
