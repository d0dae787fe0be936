#include "model/compute_threads.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <torch/torch.h>

namespace rilo::model {
namespace {

TEST(ComputeThreadsTest, OneIntraOpThreadAndOneOpenBlasThread) {
  const bool openblas = UseOneComputeThread();
  EXPECT_EQ(torch::get_num_threads(), 1);
  using GetThreads = int (*)();
  auto* get_threads = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  EXPECT_EQ(openblas, get_threads != nullptr);
  if (get_threads != nullptr) {
    EXPECT_EQ(get_threads(), 1);
  }
}

}  // namespace
}  // namespace rilo::model
