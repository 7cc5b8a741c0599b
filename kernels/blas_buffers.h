// OpenBLAS takes one work buffer (128 MiB of address space in Debian's build) for each thread
// that calls it, the first time, and when that allocation fails it retries forever
// (blas_memory_alloc in OpenBLAS's memory.c): a run that reaches its address-space limit
// inside BLAS would hang instead of ending "out of memory". reserve_blas_buffers() lets
// every thread that will call BLAS (the caller with OpenBLAS's own threads, and each OpenMP
// thread of our kernels, best effort) take its buffer once, early; later calls reuse them.
#pragma once

#include <cstdint>

namespace bdflat::kernels {

// The threads our parallel regions may use (`requested`, > 0) so that BLAS cannot hang at an
// address-space limit: 1 when RLIMIT_AS is set (ulimit -v, prlimit --as) and the BLAS is
// OpenBLAS, since a second concurrent BLAS call can take a new buffer slot whose failed
// allocation loops forever (seen at 2 threads under a limit: a hang instead of out of memory);
// `requested` otherwise. The output does not depend on the thread count. max_threads()
// (thread_pool.h) applies it, so every parallel region of the process follows it.
[[nodiscard]] int32_t blas_safe_threads(int32_t requested);

// Once per process (thread-safe; later calls return at once). First checks that the address
// space has room for the buffers and throws std::bad_alloc if not, so that an address-space
// limit too small for them is an out-of-memory error, not a hang. Called by the CLI at start,
// by the library entry points and before every factorization's analysis.
void reserve_blas_buffers();

}  // namespace bdflat::kernels
