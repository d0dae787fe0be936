// One compute thread per role. LibTorch's intra-op pool is set to one thread, and so is
// OpenBLAS when it is the BLAS in use: OpenBLAS's pthread build otherwise starts a worker per
// core whose idle loop spins in sched_yield, and on two cores that worker took more CPU time
// than the learner thread it served (measured on a running `rilo train`, docs/learning.md).
// Thread safety: call once per process before compute starts; later calls are harmless.
#ifndef RILO_MODEL_COMPUTE_THREADS_H_
#define RILO_MODEL_COMPUTE_THREADS_H_

namespace rilo::model {

// Returns true when OpenBLAS was found and set to one thread (false: another BLAS, whose
// threading is left as it is).
bool UseOneComputeThread();

// Whether this CPU has bfloat16 arithmetic (AVX512-BF16 or AMX-BF16), which the bf16
// convolutions of Precision::kBFloat16 need to be fast: elsewhere oneDNN falls back to
// emulation or reference code.
bool CpuHasBf16Compute();

}  // namespace rilo::model

#endif  // RILO_MODEL_COMPUTE_THREADS_H_
