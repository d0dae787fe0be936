#include "model/compute_threads.h"

#include <dlfcn.h>

#include <torch/torch.h>

namespace rilo::model {

bool UseOneComputeThread() {
  torch::set_num_threads(1);
  // Looked up at run time: the BLAS behind LibTorch is whatever the system's libblas.so.3
  // alternative points to, and only OpenBLAS has this entry point.
  using SetThreads = void (*)(int);
  auto* set_threads = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set_threads == nullptr) return false;
  set_threads(1);
  return true;
}

bool CpuHasBf16Compute() {
  return __builtin_cpu_supports("avx512bf16") || __builtin_cpu_supports("amx-bf16");
}

}  // namespace rilo::model
