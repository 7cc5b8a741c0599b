// The CLI's allocator settings. The IPM's temporaries of 1-10 MB per vector are freed and
// allocated again in every iteration; glibc's malloc returns the freed top of its heap to the
// kernel once more than its (dynamic) trim threshold is free and serves large requests with
// fresh mmap'd pages, so each IPM iteration at 100K faces faulted in ~28 MB of new, zeroed
// pages. keep_freed_heap() makes freed memory stay in the process for reuse instead.
// Measured (bench/RESULTS.md, "Allocator"): the horse.ply subproblem replay 8.8 -> 7.2 s at
// 2 threads, 421K -> 166K page faults, the same peak RSS. The library leaves the allocator
// alone (process-wide settings are the program's choice); its README section names the
// equivalent GLIBC_TUNABLES for library and Python callers.
#pragma once

namespace bdflat::cli {

// mmap threshold 256 MiB, trim threshold 1 GiB (glibc only; elsewhere a no-op). Call once,
// first thing in main.
void keep_freed_heap();

}  // namespace bdflat::cli
