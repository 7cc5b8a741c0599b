// The CLI's allocator settings. The IPM's temporaries of 1-10 MB per vector are freed and
// allocated again in every iteration; glibc's malloc returns the freed top of its heap to the
// kernel once more than its (dynamic) trim threshold is free and serves large requests with
// fresh mmap'd pages, which the next iteration faults in again (a 22-iteration solve at 100K
// faces: 421K page faults, 166K with these settings). keep_freed_heap() makes freed memory
// stay in the process for reuse instead. Measured (bench/RESULTS.md, "Session 21"): the
// horse.ply subproblem replay's IPM 8.9 -> 7.3 s at 2 threads, the same peak RSS. The library
// leaves the allocator alone (process-wide settings are the program's choice); the README's
// library section names the equivalent GLIBC_TUNABLES for library and Python callers.
#pragma once

namespace bdflat::cli {

// mmap threshold 256 MiB and trim threshold 1 GiB (32 MiB and 256 MiB on glibc < 2.35; no-op
// without glibc). Call once, first thing in main.
void keep_freed_heap();

}  // namespace bdflat::cli
