// parallel_for / parallel_sum determinism (bit-identical at 1 and 2 threads), the
// parallel_blocks partition, and the fixed-pattern GatherMap / upper_pattern helpers against direct
// dense summation.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <vector>

#include "kernels/fixed_pattern_assembly.h"
#include "kernels/parallel_for.h"

namespace bdflat::kernels {
namespace {

TEST_CASE("kernels.parallel.sum_independent_of_threads") {
  const int64_t n = 1'000'003;
  std::vector<double> v(static_cast<size_t>(n));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1e3, 1e3);
  for (auto& x : v) x = U(rng) * std::pow(10.0, static_cast<int>(U(rng)) % 8);
  double s1, s2, m1, m2;
  {
    ScopedNumThreads t(1);
    s1 = parallel_sum(n, [&](int64_t i) { return v[static_cast<size_t>(i)]; });
    m1 = parallel_max(n, -1e300, [&](int64_t i) { return v[static_cast<size_t>(i)]; });
  }
  {
    ScopedNumThreads t(2);
    s2 = parallel_sum(n, [&](int64_t i) { return v[static_cast<size_t>(i)]; });
    m2 = parallel_max(n, -1e300, [&](int64_t i) { return v[static_cast<size_t>(i)]; });
  }
  CHECK(s1 == s2);  // bitwise
  CHECK(m1 == m2);
  CHECK(m1 == *std::max_element(v.begin(), v.end()));
  long double ref = 0;
  for (double x : v) ref += x;
  CHECK(std::abs(static_cast<double>(ref) - s1) <=
        1e-9 * std::abs(static_cast<double>(ref)) + 1e-3);
  std::vector<int64_t> out(static_cast<size_t>(n), 0);
  parallel_for(n, [&](int64_t i) { out[static_cast<size_t>(i)] = 2 * i; });
  bool all = true;
  for (int64_t i = 0; i < n; ++i) all = all && out[static_cast<size_t>(i)] == 2 * i;
  CHECK(all);
}

TEST_CASE("kernels.parallel.blocks_cover_each_index_once") {
  for (const int64_t n : {int64_t{0}, int64_t{5}, kVectorChunk, 3 * kVectorChunk + 17}) {
    for (const int32_t threads : {1, 2}) {
      ScopedNumThreads t(threads);
      std::vector<int32_t> hits(static_cast<size_t>(n), 0);
      std::vector<char> bad(static_cast<size_t>(n / kVectorChunk + 1), 0);
      parallel_blocks(n, [&](int64_t lo, int64_t hi) {  // no doctest macros on worker threads
        if (!(lo < hi && hi - lo <= kVectorChunk && lo % kVectorChunk == 0)) {
          bad[static_cast<size_t>(lo / kVectorChunk)] = 1;
        }
        for (int64_t i = lo; i < hi; ++i) ++hits[static_cast<size_t>(i)];
      });
      CHECK(std::count(bad.begin(), bad.end(), 1) == 0);
      CHECK(std::count(hits.begin(), hits.end(), 1) == n);
    }
  }
}

TEST_CASE("kernels.assembly.gather_matches_direct_sum") {
  std::mt19937 rng(9);
  const int n = 40;
  // Random 3x3 dense blocks on random index triples, summed into the upper pattern.
  std::vector<std::array<int32_t, 3>> blocks(500);
  std::uniform_int_distribution<int32_t> I(0, n - 1);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<std::pair<int32_t, int32_t>> entries;
  for (auto& b : blocks) {
    b = {I(rng), I(rng), I(rng)};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        if (b[a] <= b[c]) entries.emplace_back(b[a], b[c]);
      }
    }
  }
  const SparseMatrix pat = upper_pattern(n, entries);
  CHECK(pat.isCompressed());
  for (int j = 0; j < n; ++j) CHECK(value_position(pat, j, j) >= 0);  // diagonal always present
  std::vector<int64_t> target;
  std::vector<double> contrib;
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(n, n);
  for (const auto& b : blocks) {
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) {
        if (b[a] > b[c]) continue;
        const double v = U(rng);
        target.push_back(value_position(pat, b[a], b[c]));
        contrib.push_back(v);
        ref(b[a], b[c]) += v;
      }
    }
  }
  for (int64_t t : target) REQUIRE(t >= 0);
  const GatherMap map(target, pat.nonZeros());
  CHECK(map.num_contributions() == static_cast<int64_t>(contrib.size()));
  SparseMatrix M = pat;
  map.gather(contrib.data(), M.valuePtr());
  CHECK((Eigen::MatrixXd(M) - ref).norm() <= 1e-12 * ref.norm());
  CHECK(value_position(pat, n - 1, 0) == -1);  // lower triangle never stored
}

}  // namespace
}  // namespace bdflat::kernels
