// The threads of our parallel loops (kernels/parallel_for.h, supernodal_ldl): a process-wide
// pool of workers that sleep on a condition variable between parallel regions (passive
// waiting: an idle worker takes no CPU), plus the calling thread. This replaces OpenMP, whose
// libgomp spin-waits after each region unless OMP_WAIT_POLICY=passive is in the environment
// before the library loads, which a library cannot arrange for its callers (issue 14).
// Invariants: one team at a time (a second caller thread runs its region serially), a
// parallel region entered from inside a team runs serially on that thread, work is handed out
// in chunks by an atomic counter (no result may depend on which thread ran a chunk), and the
// first exception thrown by any participant is rethrown on the caller after all finished.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>

namespace bdflat::kernels {

// CPUs this process may run on (its affinity mask, e.g. under Slurm), at least 1.
int32_t default_threads();

// Threads a parallel region started on the calling thread may use: the innermost
// ScopedNumThreads's count on this thread, else default_threads(); 1 under an address-space
// limit with OpenBLAS (blas_safe_threads, blas_buffers.h).
int32_t max_threads();

// True on a thread that is running part of a parallel region (the caller or a worker).
bool in_parallel_region();

namespace detail {

// This thread's thread count (0 = default_threads()); see ScopedNumThreads.
int32_t thread_count_override();
void set_thread_count_override(int32_t threads);

// Runs body(ctx) once on each of `threads` threads: the caller and threads - 1 pool workers
// (created on first use, kept asleep in between). Returns when every participant has
// returned. A worker that wakes after the caller's body has returned is not waited for and
// does not run it, so body must hand out its work dynamically (WorkCounter) and let the
// caller do all of it if need be. Serial (body on the caller alone) when threads <= 1, inside
// a region, or while another thread's team runs. Rethrows the first exception of a body.
void run_team(int32_t threads, void (*body)(void*), void* ctx);

// Chunks [lo, hi) of [0, n), handed out in index order to whichever thread asks first.
class WorkCounter {
 public:
  WorkCounter(int64_t n, int64_t chunk) : n_(n), chunk_(std::max<int64_t>(chunk, 1)) {}
  // The next chunk; false when none is left or after cancel().
  bool take(int64_t& lo, int64_t& hi) {
    if (cancelled_.load(std::memory_order_relaxed)) return false;
    lo = next_.fetch_add(chunk_, std::memory_order_relaxed);
    if (lo >= n_) return false;
    hi = std::min(n_, lo + chunk_);
    return true;
  }
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }  // after an exception

 private:
  std::atomic<int64_t> next_{0};
  std::atomic<bool> cancelled_{false};
  int64_t n_, chunk_;
};

}  // namespace detail

// Runs body(counter) once on each thread of a team of up to max_threads() threads (no more
// than there are chunks); every call takes chunks from the shared detail::WorkCounter until
// none is left. For per-thread state (a workspace built once per thread, not per chunk).
template <class Body>
void parallel_team(int64_t n, int64_t chunk, Body&& body) {
  detail::WorkCounter counter(n, chunk);
  const int64_t chunks =
      n <= 0 ? 0 : (n + std::max<int64_t>(chunk, 1) - 1) / std::max<int64_t>(chunk, 1);
  const auto threads = static_cast<int32_t>(std::min<int64_t>(max_threads(), chunks));
  struct Ctx {
    Body* body;
    detail::WorkCounter* counter;
  } ctx{&body, &counter};
  detail::run_team(
      threads,
      [](void* p) {
        auto& c = *static_cast<Ctx*>(p);
        try {
          (*c.body)(*c.counter);
        } catch (...) {
          c.counter->cancel();  // the others stop at their next chunk
          throw;
        }
      },
      &ctx);
}

}  // namespace bdflat::kernels
