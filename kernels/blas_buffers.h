// OpenBLAS takes one work buffer (128 MiB of address space in Debian's build) for each thread
// that calls it, the first time, and when that allocation fails it retries forever
// (blas_memory_alloc in OpenBLAS's memory.c): a run that reaches its address-space limit
// inside BLAS would hang instead of ending "out of memory". reserve_blas_buffers() lets
// every thread that will call BLAS (the caller with OpenBLAS's own threads, and each OpenMP
// thread of our kernels, best effort) take its buffer once, early; later calls reuse them.
#pragma once

namespace bdflat::kernels {

// Once per process (thread-safe; later calls return at once). First checks that the address
// space has room for the buffers and throws std::bad_alloc if not, so that an address-space
// limit too small for them is an out-of-memory error, not a hang. Called by the CLI at start,
// by the library entry points and before every factorization's analysis.
void reserve_blas_buffers();

}  // namespace bdflat::kernels
