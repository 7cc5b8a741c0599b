// kernels/thread_pool.h and the loops on it (parallel_for.h): every index visited once at any
// thread count, a team really runs on two threads, nested regions run serially on their
// thread, reductions bit-identical at 1..8 threads, exceptions reach the caller and leave the
// pool usable, ScopedNumThreads is per thread and restores, concurrent callers, fork.
// No doctest macros on worker threads (doctest is not thread-safe): results are collected.
#include "kernels/thread_pool.h"

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "kernels/parallel_for.h"

namespace bdflat::kernels {
namespace {

// Waits until `count` participants arrived (true) or 30 s passed (false: no second thread
// ever joined; not a timing assertion, a guard against hanging the test).
bool arrive_and_wait(std::atomic<int32_t>& arrived, int32_t count) {
  arrived.fetch_add(1);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (arrived.load() < count) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}

// A team of two whose participants both wait for each other: true iff two threads ran it.
bool two_threads_meet() {
  const ScopedNumThreads two(2);
  std::atomic<int32_t> arrived{0};
  std::atomic<int32_t> met{0};
  parallel_team(2, 1, [&](detail::WorkCounter& work) {
    int64_t lo = 0, hi = 0;
    if (!work.take(lo, hi)) return;  // each participant takes one of the two chunks
    if (arrive_and_wait(arrived, 2)) met.fetch_add(1);
  });
  return met.load() == 2;
}

TEST_CASE("kernels.pool.every_index_once_at_any_thread_count") {
  for (const int32_t threads : {1, 2, 3, 4, 7}) {
    const ScopedNumThreads t(threads);
    CHECK(max_threads() == threads);
    for (const int64_t n :
         {int64_t{0}, int64_t{1}, kSerialThreshold - 1, kSerialThreshold, int64_t{100'003}}) {
      std::vector<int32_t> hits(static_cast<size_t>(n), 0);
      parallel_for(n, [&](int64_t i) { ++hits[static_cast<size_t>(i)]; });
      CHECK(std::count(hits.begin(), hits.end(), 1) == n);
      std::vector<int32_t> small(static_cast<size_t>(n), 0);  // threshold 1: even n = 1, 2
      parallel_for(
          n, [&](int64_t i) { ++small[static_cast<size_t>(i)]; }, 1);
      CHECK(std::count(small.begin(), small.end(), 1) == n);
    }
  }
}

TEST_CASE("kernels.pool.team_runs_on_two_threads") {
  CHECK(two_threads_meet());
  CHECK(two_threads_meet());  // the sleeping worker is woken again
}

TEST_CASE("kernels.pool.nested_region_runs_serially_on_its_thread") {
  const ScopedNumThreads two(2);
  CHECK_FALSE(in_parallel_region());
  const int64_t n = 64, m = 10'000;
  std::vector<char> serial(static_cast<size_t>(n), 0), flagged(static_cast<size_t>(n), 0);
  std::vector<int32_t> inner_hits(static_cast<size_t>(n * m), 0);
  parallel_for(
      n,
      [&](int64_t i) {
        flagged[static_cast<size_t>(i)] = in_parallel_region() ? 1 : 0;
        const std::thread::id me = std::this_thread::get_id();
        bool same = true;
        parallel_for(m, [&](int64_t j) {  // above the serial threshold: serial only as nested
          same = same && std::this_thread::get_id() == me;
          ++inner_hits[static_cast<size_t>(i * m + j)];
        });
        serial[static_cast<size_t>(i)] = same ? 1 : 0;
      },
      1);
  CHECK_FALSE(in_parallel_region());  // cleared again on the caller
  CHECK(std::count(flagged.begin(), flagged.end(), 1) == n);
  CHECK(std::count(serial.begin(), serial.end(), 1) == n);
  CHECK(std::count(inner_hits.begin(), inner_hits.end(), 1) == n * m);
}

TEST_CASE("kernels.pool.reductions_bit_identical_at_any_thread_count") {
  const int64_t n = 777'777;
  std::vector<double> v(static_cast<size_t>(n));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (auto& x : v) x = U(rng) * std::pow(10.0, 6.0 * U(rng));
  auto at = [&](int64_t i) { return v[static_cast<size_t>(i)]; };
  double sum1 = 0, max1 = 0;
  {
    const ScopedNumThreads one(1);
    sum1 = parallel_sum(n, at);
    max1 = parallel_max(n, -1e300, at);
  }
  for (const int32_t threads : {2, 3, 8}) {
    const ScopedNumThreads t(threads);
    CHECK(parallel_sum(n, at) == sum1);  // bitwise
    CHECK(parallel_max(n, -1e300, at) == max1);
  }
  CHECK(max1 == *std::max_element(v.begin(), v.end()));
}

TEST_CASE("kernels.pool.exception_reaches_caller_and_pool_stays_usable") {
  const ScopedNumThreads two(2);
  const int64_t n = 50'000;
  bool caught = false;
  try {
    parallel_for(n, [&](int64_t i) {
      if (i == n - 1) throw std::runtime_error("index " + std::to_string(i));
    });
  } catch (const std::runtime_error& e) {
    caught = std::string(e.what()) == "index 49999";
  }
  CHECK(caught);
  // Both participants of a two-thread team throw: one exception arrives.
  std::atomic<int32_t> arrived{0};
  int32_t rethrown = 0;
  try {
    parallel_team(2, 1, [&](detail::WorkCounter& work) {
      int64_t lo = 0, hi = 0;
      if (!work.take(lo, hi)) return;
      arrive_and_wait(arrived, 2);
      throw std::out_of_range("chunk");
    });
  } catch (const std::out_of_range&) {
    ++rethrown;
  }
  CHECK(rethrown == 1);
  CHECK_FALSE(in_parallel_region());
  CHECK(two_threads_meet());  // the worker went back to sleep and is woken again
  std::vector<int32_t> hits(static_cast<size_t>(n), 0);
  parallel_for(n, [&](int64_t i) { ++hits[static_cast<size_t>(i)]; });
  CHECK(std::count(hits.begin(), hits.end(), 1) == n);
}

TEST_CASE("kernels.pool.thread_count_is_per_thread_and_restored") {
  const int32_t def = max_threads();
  CHECK(def == default_threads());
  CHECK(def >= 1);
  {
    const ScopedNumThreads three(3);
    CHECK(max_threads() == 3);
    {
      const ScopedNumThreads keep(0);  // 0 = unchanged
      CHECK(max_threads() == 3);
      const ScopedNumThreads one(1);
      CHECK(max_threads() == 1);
    }
    CHECK(max_threads() == 3);
    int32_t other = -1;
    std::thread([&] { other = max_threads(); }).join();
    CHECK(other == def);  // another thread keeps the default
  }
  CHECK(max_threads() == def);
}

TEST_CASE("kernels.pool.concurrent_callers_get_correct_results") {
  // Two user threads with parallel regions at once: one has the pool, the other runs its
  // regions serially while the pool is busy; every result is the same as alone.
  const int64_t n = 200'001;
  std::vector<double> v(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i)
    v[static_cast<size_t>(i)] = std::sin(0.001 * static_cast<double>(i));
  auto at = [&](int64_t i) { return v[static_cast<size_t>(i)]; };
  const double want = [&] {
    const ScopedNumThreads one(1);
    return parallel_sum(n, at);
  }();
  std::atomic<int32_t> wrong{0};
  auto caller = [&] {
    const ScopedNumThreads two(2);
    for (int r = 0; r < 50; ++r) {
      if (parallel_sum(n, at) != want) wrong.fetch_add(1);
    }
  };
  std::thread a(caller), b(caller);
  a.join();
  b.join();
  CHECK(wrong.load() == 0);
}

TEST_CASE("kernels.pool.forked_child_has_working_pool") {
  REQUIRE(two_threads_meet());  // the parent's pool has a worker now
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // the child has no workers of the parent's pool: it must make its own
    _exit(two_threads_meet() ? 0 : 1);
  }
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

}  // namespace
}  // namespace bdflat::kernels
