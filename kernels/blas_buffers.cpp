// reserve_blas_buffers(); see blas_buffers.h.
#include "kernels/blas_buffers.h"

#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <latch>
#include <mutex>
#include <new>
#include <thread>
#include <vector>

#include "kernels/blas_info.h"
#include "kernels/blas_symbols.h"
#include "kernels/memory_info.h"
#include "kernels/thread_pool.h"

namespace bdflat::kernels {
namespace {

constexpr size_t kBufferBytes = size_t{130} << 20;  // OpenBLAS BUFFER_SIZE (128 MiB) + pages
constexpr int kWarmSize = 256;  // a product large enough for OpenBLAS to use its threads
constexpr std::chrono::milliseconds kWarmWindow{40};

// C = A B' of kWarmSize squares: the BLAS call that makes the calling thread (and, outside a
// parallel region, OpenBLAS's workers) take their buffers.
void warm_gemm() {
  const int n = kWarmSize;
  const double one = 1.0, zero = 0.0;
  std::vector<double> a(static_cast<size_t>(n) * n, 1.0), c(a.size(), 0.0);
  dgemm_("N", "T", &n, &n, &n, &one, a.data(), &n, a.data(), &n, &zero, c.data(), &n);
}

void reserve_once() {
  const int threads = std::max(1, max_threads());  // blas_safe_threads applied
  // Room for one buffer per thread and one more (measured with OpenBLAS 0.3.21: +131 MiB for
  // the first call, +72 MiB for two more threads' calls incl. their stacks and malloc arenas),
  // reserved without access (PROT_NONE counts against RLIMIT_AS like the real buffers) and
  // released at once.
  const size_t bytes = kBufferBytes * static_cast<size_t>(threads + 1);
  void* p = mmap(nullptr, bytes, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  munmap(p, bytes);
  if (loaded_blas().vendor != "OpenBLAS") return;
  warm_gemm();
  // Our kernels call BLAS from up to `threads` pool threads at once, OpenBLAS at one thread
  // each: OpenBLAS's buffers are a shared table of slots, one per concurrent call, so as many
  // calls at once take that many slots. (Not through the pool: a worker that wakes late
  // leaves its share to the others, thread_pool.h.) The latch starts them together and each
  // keeps multiplying for kWarmWindow, so that the calls overlap even on a loaded machine
  // (best effort: a thread not scheduled at all in the window takes no slot).
  const ScopedBlasThreads one_blas_thread(1);
  std::latch start(threads);
  std::vector<std::thread> team;
  team.reserve(static_cast<size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    team.emplace_back([&start] {
      start.arrive_and_wait();
      const auto until = std::chrono::steady_clock::now() + kWarmWindow;
      do {
        warm_gemm();
      } while (std::chrono::steady_clock::now() < until);
    });
  }
  for (std::thread& th : team) th.join();
}

}  // namespace

int32_t blas_safe_threads(int32_t requested) {
  // Read once: max_threads() asks at every parallel region.
  static const bool kOneThread =
      address_space_limit_bytes() >= 0 && loaded_blas().vendor == "OpenBLAS";
  return kOneThread ? std::min(requested, 1) : requested;
}

void reserve_blas_buffers() {
  static std::once_flag once;
  std::call_once(once, reserve_once);
}

}  // namespace bdflat::kernels
