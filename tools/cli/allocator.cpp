// See allocator.h.
#include "allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bdflat::cli {

void keep_freed_heap() {
#if defined(__GLIBC__)
  // Setting either value turns off glibc's dynamic adjustment of both, and a trim threshold
  // alone would leave the mmap threshold at 128 KiB (every vector mmap'd: 2.5x slower), so
  // the trim threshold is set only after an mmap threshold was accepted. glibc before 2.35
  // refuses mmap thresholds above 32 MiB on 64-bit: then 32 MiB and 256 MiB (measured 7.75 s
  // against 7.2 s for the pair below and 8.8 s for the defaults).
  if (mallopt(M_MMAP_THRESHOLD, 256 << 20) == 1) {
    (void)mallopt(M_TRIM_THRESHOLD, 1 << 30);
  } else if (mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1) {
    (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
  }
#endif
}

}  // namespace bdflat::cli
