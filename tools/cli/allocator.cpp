// See allocator.h.
#include "allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bdflat::cli {

void keep_freed_heap() {
#if defined(__GLIBC__)
  // Setting either value turns off glibc's dynamic adjustment of both: set both.
  (void)mallopt(M_MMAP_THRESHOLD, 256 << 20);
  (void)mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace bdflat::cli
