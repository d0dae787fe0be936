#include "common/allocator.h"

#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rilo {

// GCC says a sanitizer is on with __SANITIZE_*__, clang with __has_feature.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RILO_SANITIZER_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define RILO_SANITIZER_MALLOC 1
#endif
#endif

bool KeepFreedMemoryForReuse() {
#if defined(RILO_SANITIZER_MALLOC)
  // The sanitizers bring their own malloc, which answers mallopt and ignores it (ThreadSanitizer
  // maps every large block afresh: allocator_test failed there).
  return false;
#elif defined(__GLIBC__)
  // M_MMAP_MAX 0: every block from the heap; M_TRIM_THRESHOLD at its largest: never shrink
  // it. Not in a thread's own arena: it is made of 64 MiB heaps and maps a larger block afresh
  // whatever M_MMAP_MAX says (a 256 MiB block freed and taken again on a thread faulted all
  // its 65536 pages both times). M_ARENA_MAX 1 would avoid that, but the threads then share
  // one arena's lock, and the pipelines ran slower with it (docs/performance.md).
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
#else
  return false;
#endif
}

}  // namespace rilo
