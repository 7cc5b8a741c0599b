// parallel_for / parallel_sum: parallel loops (on kernels/thread_pool.h's threads) whose
// results do not depend on the thread count. Loops below kSerialThreshold run serially.
// Reductions split [0, n) into fixed chunks of kReductionChunk (independent of threads), sum
// each chunk serially, then add the chunk sums in chunk order, so the floating-point result
// is bit-identical at any number of threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "kernels/blas_info.h"
#include "kernels/thread_pool.h"

namespace bdflat::kernels {

inline constexpr int64_t kSerialThreshold = 4096;  // below this many items: no threads
inline constexpr int64_t kReductionChunk = 2048;   // fixed chunk of deterministic reductions

// Calls f(i) for i in [0, n). f must only write to data owned by index i. The threads take
// contiguous chunks of about n / (4 threads) indices as they become free (a thread the
// machine does not schedule holds up at most its one chunk).
template <class F>
void parallel_for(int64_t n, F&& f, int64_t serial_threshold = kSerialThreshold) {
  const int32_t threads = in_parallel_region() ? 1 : max_threads();
  if (n < serial_threshold || threads <= 1) {
    for (int64_t i = 0; i < n; ++i) f(i);
    return;
  }
  const int64_t chunks = 4 * static_cast<int64_t>(threads);
  parallel_team(n, (n + chunks - 1) / chunks, [&](detail::WorkCounter& work) {
    int64_t lo = 0, hi = 0;
    while (work.take(lo, hi)) {
      for (int64_t i = lo; i < hi; ++i) f(i);
    }
  });
}

inline constexpr int64_t kVectorChunk = 32768;  // elements per task of parallel_blocks

// Calls f(lo, hi) for the fixed blocks [lo, hi) of [0, n) (kVectorChunk each), in parallel:
// element-wise vector work (axpy and the like), whose result is independent of the blocks.
template <class F>
void parallel_blocks(int64_t n, F&& f) {
  const int64_t blocks = (n + kVectorChunk - 1) / kVectorChunk;
  parallel_for(
      blocks, [&](int64_t b) { f(b * kVectorChunk, std::min(n, (b + 1) * kVectorChunk)); }, 4);
}

// Returns sum_i f(i), summed in a fixed order (see the file comment).
template <class F>
double parallel_sum(int64_t n, F&& f) {
  const int64_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
  std::vector<double> partial(static_cast<size_t>(std::max<int64_t>(chunks, 0)), 0.0);
  parallel_for(
      chunks,
      [&](int64_t c) {
        const int64_t lo = c * kReductionChunk, hi = std::min(n, lo + kReductionChunk);
        double acc = 0.0;
        for (int64_t i = lo; i < hi; ++i) acc += f(i);
        partial[static_cast<size_t>(c)] = acc;
      },
      2);
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

// Returns max_i f(i) (init if n == 0); max is order independent, chunked for threads.
template <class F>
double parallel_max(int64_t n, double init, F&& f) {
  const int64_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
  std::vector<double> partial(static_cast<size_t>(std::max<int64_t>(chunks, 0)), init);
  parallel_for(
      chunks,
      [&](int64_t c) {
        const int64_t lo = c * kReductionChunk, hi = std::min(n, lo + kReductionChunk);
        double acc = init;
        for (int64_t i = lo; i < hi; ++i) acc = std::max(acc, f(i));
        partial[static_cast<size_t>(c)] = acc;
      },
      2);
  double total = init;
  for (double p : partial) total = std::max(total, p);
  return total;
}

// Sets the calling thread's thread count of our parallel loops (max_threads()) for the
// lifetime of the object (0 = leave unchanged) and keeps OpenBLAS on one thread meanwhile,
// whatever `threads` is: OpenBLAS's results depend on its own thread count (measured:
// penner-closed-myles/block's UV differed between 1 and 2 OpenBLAS threads through CHOLMOD),
// and at --threads 1 its idle threads kept the second core busy spinning in sched_yield
// (helmet: 194% CPU, the second core all system time). Our parallelism is the pool's threads
// over independent work (kernels/parallel_for.h, supernodal_ldl).
class ScopedNumThreads {
 public:
  explicit ScopedNumThreads(int32_t threads)
      : blas_(1), previous_(detail::thread_count_override()) {
    if (threads > 0) detail::set_thread_count_override(threads);
  }
  ~ScopedNumThreads() { detail::set_thread_count_override(previous_); }
  ScopedNumThreads(const ScopedNumThreads&) = delete;
  ScopedNumThreads& operator=(const ScopedNumThreads&) = delete;

 private:
  ScopedBlasThreads blas_;
  int32_t previous_ = 0;
};

}  // namespace bdflat::kernels
