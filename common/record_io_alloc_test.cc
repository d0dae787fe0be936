// A declared record length is checked against the cap before any buffer is sized for it.
// This binary replaces operator new to record the largest request made while reading.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "common/crc32c.h"
#include "common/record_io.h"

namespace {
std::atomic<size_t> g_largest{0};
std::atomic<bool> g_watching{false};
}  // namespace

// The replacement pair below is malloc/free on both sides, which GCC cannot see across
// the two functions.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(size_t size) {
  if (g_watching.load(std::memory_order_relaxed)) {
    size_t seen = g_largest.load(std::memory_order_relaxed);
    while (size > seen && !g_largest.compare_exchange_weak(seen, size)) {
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace rilo {
namespace {

TEST(RecordReaderAllocationTest, OversizedLengthIsRejectedWithoutAllocatingForIt) {
  for (const uint64_t declared : {uint64_t{1} << 40, uint64_t{64} << 20, uint64_t{2} << 20}) {
    std::string bytes(reinterpret_cast<const char*>(&declared), 8);
    const uint32_t crc = crc32c::Mask(crc32c::Value(bytes.data(), 8));
    bytes.append(reinterpret_cast<const char*>(&crc), 4);
    bytes += std::string(64, 'z');

    RecordReaderOptions options;
    options.mode = ReadMode::kTolerant;
    options.max_record_bytes = 1 << 20;
    options.buffer_bytes = 4096;
    g_largest = 0;
    g_watching = true;
    {
      RecordReader reader(MakeMemorySource(bytes), options);
      std::string_view payload;
      EXPECT_FALSE(reader.Next(&payload));
      EXPECT_EQ(reader.report().problem_count, 1u);
      EXPECT_EQ(reader.report().problems[0].kind, ReadProblem::Kind::kOversizedLength);
    }
    g_watching = false;
    EXPECT_LT(g_largest.load(), size_t{64} << 10) << "declared " << declared;
  }
}

}  // namespace
}  // namespace rilo
