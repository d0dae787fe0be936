#include "common/shard_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace rilo {
namespace {

TEST(ShardPoolTest, RunsEveryShardOnceEachOnItsOwnThread) {
  ShardPool pool(3);
  for (int round = 0; round < 100; ++round) {
    std::vector<int> calls(3, 0);
    std::vector<std::thread::id> ids(3);
    pool.Run([&](int s) {
      ++calls[static_cast<size_t>(s)];
      ids[static_cast<size_t>(s)] = std::this_thread::get_id();
    });
    EXPECT_EQ(calls, std::vector<int>({1, 1, 1}));
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // shard 0 runs on the caller
    EXPECT_NE(ids[1], ids[0]);
    EXPECT_NE(ids[2], ids[1]);
  }
}

TEST(ShardPoolTest, AShardsExceptionReachesTheCallerAndThePoolGoesOn) {
  ShardPool pool(2);
  std::atomic<int> finished{0};
  EXPECT_THROW(pool.Run([&](int s) {
    if (s == 1) throw std::runtime_error("shard 1 failed");
    ++finished;
  }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 1);  // shard 0 still ran to its end
  int sum = 0;
  std::mutex m;
  pool.Run([&](int s) {
    std::lock_guard<std::mutex> lock(m);
    sum += s + 1;
  });
  EXPECT_EQ(sum, 3);
}

TEST(ShardPoolTest, OneShardRunsOnTheCallerAlone) {
  ShardPool pool(1);
  int calls = 0;
  pool.Run([&](int s) {
    EXPECT_EQ(s, 0);
    ++calls;
  });
  EXPECT_EQ(calls, 1);
}

TEST(ShardPoolTest, QueuedItemsGoToWhicheverThreadIsFree) {
  ShardPool pool(2);
  constexpr int kItems = 10;
  std::vector<int> calls(kItems, 0);
  std::atomic<int> others_done{0};
  std::atomic<bool> waited_out{false};
  // The first item taken holds its thread until every other item has run, which only a queue
  // can do: with a fixed split its thread would still own half of them.
  std::atomic<bool> first_taken{false};
  pool.RunQueue(kItems, [&](int item) {
    ++calls[static_cast<size_t>(item)];
    if (!first_taken.exchange(true)) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (others_done.load() < kItems - 1) {
        if (std::chrono::steady_clock::now() > deadline) {
          waited_out = true;
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      return;
    }
    ++others_done;
  });
  EXPECT_FALSE(waited_out.load());
  EXPECT_EQ(calls, std::vector<int>(kItems, 1));
}

TEST(ShardPoolTest, AQueuedItemsExceptionComesAfterEveryItemRan) {
  ShardPool pool(2);
  std::atomic<int> ran{0};
  try {
    pool.RunQueue(8, [&](int item) {
      ++ran;
      if (item == 5) throw std::runtime_error("item 5");
      if (item == 6) throw std::logic_error("item 6");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 5");  // the first by item index
  }
  EXPECT_EQ(ran.load(), 8);
  int calls = 0;
  pool.RunQueue(0, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

int64_t StatesIn(const std::vector<int64_t>& lengths, int64_t from, int64_t to) {
  return std::accumulate(lengths.begin() + from, lengths.begin() + to, int64_t{0});
}

TEST(ShardColumnsTest, SplitsStatesEvenlyInOrder) {
  const std::vector<int64_t> lengths = {1, 9, 2, 2, 8, 3, 1, 6};  // 32 states
  EXPECT_EQ(ShardColumns(lengths, 1), std::vector<int64_t>({0, 8}));
  const std::vector<int64_t> two = ShardColumns(lengths, 2);
  ASSERT_EQ(two.size(), 3u);
  EXPECT_EQ(StatesIn(lengths, 0, two[1]), 14);  // the closest cut to 16: 14 | 18
  const std::vector<int64_t> four = ShardColumns(lengths, 4);
  // 10 | 4 | 11 | 7: the cuts nearest 8, 16 and 24 states.
  EXPECT_EQ(four, std::vector<int64_t>({0, 2, 4, 6, 8}));
}

TEST(ShardColumnsTest, NeverMakesAnEmptyShard) {
  EXPECT_EQ(ShardColumns({5, 1}, 3), std::vector<int64_t>({0, 1, 2}));
  EXPECT_EQ(ShardColumns({100, 1, 1}, 3), std::vector<int64_t>({0, 1, 2, 3}));
  EXPECT_EQ(ShardColumns({}, 2), std::vector<int64_t>({0}));
}

}  // namespace
}  // namespace rilo
