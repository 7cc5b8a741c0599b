// Quasidefinite KKT path with row groups (kkt_quasidefinite.cpp): orthant rows whose sparse
// parts agree up to sign (± pairs, triples, with different dense-column coefficients and
// an equality row) are merged into one unreduced row each. Checked against an independent
// dense KKT evaluation and against the normal-equation path; values that break the
// grouping on a reused pattern force a new setup instead of a wrong solve.
#include <doctest/doctest.h>

#include <random>

#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

struct GroupedProblem {
  Problem p;
  int32_t groups = 0;
};

// x = (x_0..x_{n-2}, u): u is in every orthant row (a dense column once
// dense_column_min_nnz is small). Group k has 2 or 3 rows s_r a_k' x_s + c_r u <= h_r with
// 5 random entries in a_k. Feasible and bounded: h = G x0 + s0, q = -G'z0 - A'y0, s0, z0 > 0;
// one SOC ||x|| <= R-like row block keeps every variable in a cone.
GroupedProblem grouped_problem(int n, int num_groups, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 2);
  std::vector<Eigen::RowVectorXd> rows;
  for (int g = 0; g < num_groups; ++g) {
    Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(n);
    for (int k = 0; k < 5; ++k) a[col(rng)] = U(rng);
    a[g % (n - 1)] = 1.0 + std::abs(a[g % (n - 1)]);  // >= 4 distinct entries
    const int size = g % 3 == 2 ? 3 : 2;
    const double signs[3] = {1.0, -1.0, 1.0};
    for (int r = 0; r < size; ++r) {
      Eigen::RowVectorXd row = signs[r] * a;
      row[n - 1] = -1.0 + 0.3 * U(rng);  // dense column u, different per row
      rows.push_back(row);
    }
  }
  const auto l = static_cast<int>(rows.size());
  ConeDims K{l, {n + 1}};
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(l + n + 1, n);
  for (int i = 0; i < l; ++i) G.row(i) = rows[static_cast<size_t>(i)];
  for (int j = 0; j < n; ++j) G(l + 1 + j, j) = -1.0;  // (R, x) in Q^{n+1}
  Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&]() { return U(rng); });
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(1, n, [&]() { return U(rng); });
  Eigen::VectorXd h = G * x0 + test::random_interior(K, rng);
  Eigen::VectorXd q = -G.transpose() * test::random_interior(K, rng) - A.transpose() * U(rng);
  GroupedProblem out;
  out.p = test::make_problem(Eigen::MatrixXd(), q, G, h, K, A, A * x0);
  out.groups = num_groups;
  return out;
}

Settings grouped_settings(KktMethod m) {
  Settings s;
  s.kkt_method = m;
  s.dense_column_min_nnz = 25;  // u (in all ~40 orthant rows) is the only dense column
  s.dense_column_factor = 1.0;
  return s;
}

void check_solution(const Problem& p, const Result& r) {
  REQUIRE(r.status == Status::kSolved);
  const auto k = test::check_kkt(p, r);
  const double scale =
      1.0 + std::max({p.h.lpNorm<Eigen::Infinity>(), p.q.lpNorm<Eigen::Infinity>(),
                      r.x.lpNorm<Eigen::Infinity>(), r.z.lpNorm<Eigen::Infinity>()});
  CHECK(k.pres <= 1e-7 * scale);
  CHECK(k.eqres <= 1e-7 * scale);
  CHECK(k.dres <= 1e-7 * scale);
  CHECK(k.gap <= 1e-6 * (1.0 + std::abs(k.pcost)));
}

TEST_CASE("ipm.kkt_groups.pairs_and_triples_with_dense_column") {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    const GroupedProblem g = grouped_problem(24, 18, rng);
    const KktMethod qd_method =
        seed % 2 == 0 ? KktMethod::kQuasidefiniteMumps : KktMethod::kQuasidefiniteSupernodal;
    Solver qd(grouped_settings(qd_method));
    Solver ne(grouped_settings(KktMethod::kNormalCholmod));
    auto rq = qd.solve(g.p);
    auto rn = ne.solve(g.p);
    REQUIRE(rq.has_value());
    REQUIRE(rn.has_value());
    CHECK(rq->kkt_method == qd_method);
    CHECK(rq->num_dense_columns == 1);
    CHECK(rq->num_unreduced_rows == g.groups);  // one row per group, not per G row
    check_solution(g.p, *rq);
    check_solution(g.p, *rn);
    CHECK(rq->pcost == doctest::Approx(rn->pcost).epsilon(1e-7));
  }
}

TEST_CASE("ipm.kkt_groups.broken_grouping_on_reuse_sets_up_again") {
  std::mt19937 rng(7);
  const GroupedProblem g = grouped_problem(20, 12, rng);
  Solver qd(grouped_settings(KktMethod::kQuasidefiniteMumps));
  auto r1 = qd.solve(g.p);
  REQUIRE(r1.has_value());
  check_solution(g.p, *r1);
  CHECK(r1->timings.analyses == 1);
  // Same pattern, but one sparse entry of row 1 changes: no longer a multiple of row 0.
  Problem p2 = g.p;
  bool changed = false;
  for (int j = 0; j < 19 && !changed; ++j) {
    for (SparseMatrix::InnerIterator it(p2.G, j); it; ++it) {
      if (it.row() == 1) {
        it.valueRef() *= 1.5;
        changed = true;
      }
    }
  }
  REQUIRE(changed);
  auto r2 = qd.solve(p2);
  REQUIRE(r2.has_value());
  check_solution(p2, *r2);
  CHECK(r2->timings.analyses == 1);  // a new grouping, so a new analysis
  CHECK(r2->num_unreduced_rows == g.groups + 1);
  // Values that keep the grouping reuse the analysis.
  Problem p3 = g.p;
  p3.h *= 1.1;
  auto r3 = qd.solve(p3);
  REQUIRE(r3.has_value());
  check_solution(p3, *r3);
  CHECK(r3->timings.analyses == 0);
}

}  // namespace
}  // namespace bdflat::ipm
