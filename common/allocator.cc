#include "common/allocator.h"

#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rilo {

bool KeepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // M_MMAP_MAX 0: every block from the heap (threads' arenas fall back to the main one for
  // blocks larger than their 64 MiB heaps); M_TRIM_THRESHOLD at its largest: never shrink it.
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
#else
  return false;
#endif
}

}  // namespace rilo
