#include "common/allocator.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

namespace rilo {
namespace {

long MinorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Touches a fresh 256 MiB block and frees it; returns the minor page faults that took.
long FaultsOfABigBlock() {
  constexpr size_t kBytes = size_t{256} << 20;
  const long before = MinorFaults();
  char* block = static_cast<char*>(std::malloc(kBytes));
  EXPECT_NE(block, nullptr);
  for (size_t i = 0; i < kBytes; i += 4096) block[i] = static_cast<char>(i);
  const long faults = MinorFaults() - before;
  // Keep the writes observable so the loop is not removed.
  EXPECT_EQ(block[4096 * 3], static_cast<char>(4096 * 3));
  std::free(block);
  return faults;
}

// A freed big block is reused without faulting its pages in again (glibc's default gives it
// back to the kernel, and the next one faults all 65536 pages again).
TEST(AllocatorTest, AFreedBigBlockIsReusedWithoutPageFaults) {
  if (!KeepFreedMemoryForReuse()) GTEST_SKIP() << "not glibc's malloc, or a sanitizer's";
  const long first = FaultsOfABigBlock();
  const long second = FaultsOfABigBlock();
  EXPECT_GT(first, 30000);  // most of the 65536 pages
  EXPECT_LT(second, first / 10) << "first " << first << ", second " << second;
}

}  // namespace
}  // namespace rilo
