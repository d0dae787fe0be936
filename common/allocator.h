// How the process's malloc treats large blocks. glibc by default serves blocks above 128 KiB
// to 32 MiB (its threshold adapts) with mmap and gives them back to the kernel on free, so a
// learner that allocates the same large tensors every update page-faults them in again each
// time: measured here, 1.8M minor faults in 5 training steps and most of the time in the
// kernel. KeepFreedMemoryForReuse keeps freed memory in the heap instead (no mmap for blocks,
// no trimming), so the next update reuses it: doom-myway's learner update of 16 episodes of
// 525 steps ran 434 states/s without and 4.8k with it, the grid-f policy's training step
// 1.6-1.8x faster (docs/performance.md). The cost: the process keeps its peak heap.
// Thread safety: call it once, first thing in main, before other threads start.
#ifndef RILO_COMMON_ALLOCATOR_H_
#define RILO_COMMON_ALLOCATOR_H_

namespace rilo {

// Returns false where the C library does not take the settings (not glibc, or a sanitizer's
// allocator, which ignores them).
bool KeepFreedMemoryForReuse();

}  // namespace rilo

#endif  // RILO_COMMON_ALLOCATOR_H_
