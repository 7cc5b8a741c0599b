// fill_reducing_order (CHOLMOD METIS / nested dissection / AMD): every ordering is a
// permutation, repeatable, and on a 2-D grid Laplacian (the shape of our KKT matrices) the
// MUMPS LDL' in the METIS order has far less fill than in the natural order.
#include "kernels/fill_ordering.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "kernels/fixed_pattern_assembly.h"
#include "kernels/quasidefinite_ldl.h"

namespace bdflat::kernels {
namespace {

// Upper triangle of the 5-point Laplacian + 4 I on a k x k grid (row-major vertex numbers).
SparseMatrix grid_laplacian(int k) {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  for (int r = 0; r < k; ++r) {
    for (int c = 0; c < k; ++c) {
      const int v = r * k + c;
      pairs.emplace_back(v, v);
      if (c + 1 < k) pairs.emplace_back(v, v + 1);
      if (r + 1 < k) pairs.emplace_back(v, v + k);
    }
  }
  SparseMatrix S = upper_pattern(k * k, pairs);
  for (int j = 0; j < S.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(S, j); it; ++it) it.valueRef() = it.row() == j ? 8.0 : -1.0;
  }
  return S;
}

TEST_CASE("kernels.fill_ordering.permutations_and_repeatable") {
  const SparseMatrix S = grid_laplacian(20);
  for (Ordering o : {Ordering::kMetis, Ordering::kNesdis, Ordering::kAmd, Ordering::kNatural}) {
    INFO("ordering " << to_string(o));
    auto p = fill_reducing_order(S, o);
    REQUIRE(p.has_value());
    REQUIRE(p->size() == 400);
    std::vector<int32_t> sorted = *p;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int32_t> iota(400);
    std::iota(iota.begin(), iota.end(), 0);
    CHECK(sorted == iota);
    auto p2 = fill_reducing_order(S, o);
    REQUIRE(p2.has_value());
    CHECK(*p2 == *p);
    if (o == Ordering::kNatural) CHECK(*p == iota);
  }
  SparseMatrix rect(3, 4);
  rect.makeCompressed();
  CHECK_FALSE(fill_reducing_order(rect, Ordering::kMetis).has_value());
}

TEST_CASE("kernels.fill_ordering.metis_reduces_fill_in_mumps") {
  const SparseMatrix S = grid_laplacian(40);  // bandwidth 40: natural fill ~ n * 40
  QuasidefiniteLdl natural, metis;
  REQUIRE(natural.analyze(S, Ordering::kNatural) == FactorStatus::kOk);
  REQUIRE(metis.analyze(S, Ordering::kMetis) == FactorStatus::kOk);
  INFO("nnz(L) natural " << natural.factor_nonzeros() << ", metis " << metis.factor_nonzeros());
  CHECK(metis.factor_nonzeros() < 0.6 * natural.factor_nonzeros());
  REQUIRE(metis.factorize(S, 0) == FactorStatus::kOk);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(S.rows(), -1.0, 1.0), x;
  REQUIRE(metis.solve(b, x) == FactorStatus::kOk);
  const SparseMatrix full = S.selfadjointView<Eigen::Upper>();
  CHECK((full * x - b).lpNorm<Eigen::Infinity>() <= 1e-12);
}

}  // namespace
}  // namespace bdflat::kernels
