// The worker pool of kernels/thread_pool.h: detached std::threads sleeping on a condition
// variable, one team at a time. See the header for the contract.
#include "kernels/thread_pool.h"

#include <pthread.h>
#include <sched.h>

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "kernels/blas_buffers.h"

namespace bdflat::kernels {
namespace {

thread_local int32_t tl_thread_override = 0;  // ScopedNumThreads; 0 = default_threads()
thread_local bool tl_in_team = false;

// Runs body(ctx) on the calling thread as one participant of a team; returns its exception.
std::exception_ptr run_participant(void (*body)(void*), void* ctx) {
  const bool outer = tl_in_team;  // a nested region keeps the flag of the enclosing one
  tl_in_team = true;
  std::exception_ptr error;
  try {
    body(ctx);
  } catch (...) {
    error = std::current_exception();
  }
  tl_in_team = outer;
  return error;
}

class Pool {
 public:
  // False when another thread's team is running (the caller then runs serially).
  bool run(int32_t threads, void (*body)(void*), void* ctx) {
    std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    Team team{body, ctx, nullptr};
    const int32_t seats = threads - 1;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (workers_ < seats) {  // a new worker may join this team (seen = the old generation)
        std::thread(&Pool::work, this, generation_).detach();
        ++workers_;
      }
      team_ = &team;
      ++generation_;
      seats_ = seats;
    }
    for (int32_t i = 0; i < seats; ++i) wake_.notify_one();
    std::exception_ptr error = run_participant(body, ctx);
    {
      std::unique_lock<std::mutex> lock(mutex_);
      team_ = nullptr;  // a worker waking from now on goes back to sleep
      seats_ = 0;
      done_.wait(lock, [&] { return active_ == 0; });
      if (!error) error = team.error;
    }
    if (error) std::rethrow_exception(error);
    return true;
  }

 private:
  struct Team {
    void (*body)(void*);
    void* ctx;
    std::exception_ptr error;  // the first worker's exception (guarded by mutex_)
  };

  void work(uint64_t seen) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return team_ != nullptr && generation_ != seen && seats_ > 0; });
      seen = generation_;
      --seats_;
      ++active_;
      Team* team = team_;
      lock.unlock();
      std::exception_ptr error = run_participant(team->body, team->ctx);
      lock.lock();
      if (error && !team->error) team->error = error;
      if (--active_ == 0) done_.notify_one();
    }
  }

  std::mutex busy_;   // held by the thread whose team runs
  std::mutex mutex_;  // guards everything below
  std::condition_variable wake_, done_;
  Team* team_ = nullptr;
  uint64_t generation_ = 0;  // teams started
  int32_t seats_ = 0;        // workers that may still join team_
  int32_t active_ = 0;       // workers running team_'s body
  int32_t workers_ = 0;
};

// The pool, created on first use and never destroyed (its detached workers may still be
// asleep in it while the process exits). A forked child has none of the parent's workers:
// it forgets the parent's pool (leaked) and makes its own.
Pool* g_pool = nullptr;
std::mutex g_pool_mutex;

Pool& pool() {
  std::lock_guard<std::mutex> lock(g_pool_mutex);
  if (g_pool == nullptr) {
    static const bool kAtforkRegistered = [] {
      pthread_atfork(nullptr, nullptr, [] { g_pool = nullptr; });
      return true;
    }();
    (void)kAtforkRegistered;
    g_pool = new Pool();
  }
  return *g_pool;
}

}  // namespace

int32_t default_threads() {
  static const int32_t kThreads = [] {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, static_cast<int32_t>(std::thread::hardware_concurrency()));
  }();
  return kThreads;
}

int32_t max_threads() {
  return blas_safe_threads(tl_thread_override > 0 ? tl_thread_override : default_threads());
}

bool in_parallel_region() { return tl_in_team; }

namespace detail {

int32_t thread_count_override() { return tl_thread_override; }
void set_thread_count_override(int32_t threads) { tl_thread_override = std::max(0, threads); }

void run_team(int32_t threads, void (*body)(void*), void* ctx) {
  if (threads > 1 && !tl_in_team && pool().run(threads, body, ctx)) return;
  std::exception_ptr error = run_participant(body, ctx);
  if (error) std::rethrow_exception(error);
}

}  // namespace detail
}  // namespace bdflat::kernels
