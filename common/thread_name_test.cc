#include "common/thread_name.h"

#include <gtest/gtest.h>

#include <thread>

namespace rilo {
namespace {

TEST(ThreadNameTest, NamesTheCallingThreadAndCutsLongNames) {
  std::string short_name, long_name;
  std::thread([&] {
    NameThisThread("rilo-disc");
    short_name = ThisThreadName();
    NameThisThread("rilo-actor-12345678901");
    long_name = ThisThreadName();
  }).join();
  EXPECT_EQ(short_name, "rilo-disc");
  EXPECT_EQ(long_name, "rilo-actor-1234");
}

}  // namespace
}  // namespace rilo
