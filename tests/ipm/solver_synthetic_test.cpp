// ipm::Solver on the V1-shaped synthetic SOCP (bench/synthetic_socp.h: per-triangle Q^3
// cones, the shared t and u as dense columns, the inf-norm curvature rows) at a small
// size, checked by independent KKT conditions; and a dense column combined with
// equality constraints (both go through the bordered Schur complement).
#include <doctest/doctest.h>

#include <random>

#include "bench/synthetic_socp.h"
#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

TEST_CASE("ipm.synthetic.v1_shape_kkt") {
  const Settings kkt = test::kkt_method_subcase();
  bench::SyntheticSettings ss;
  ss.triangles = 800;
  const Problem p = bench::make_synthetic_socp(ss);
  Solver solver(kkt);
  auto r = solver.solve(p);
  REQUIRE(r.has_value());
  REQUIRE(r->status == Status::kSolved);
  CHECK(r->num_dense_columns == 2);  // t and u
  CHECK(r->iterations <= 40);
  const auto k = test::check_solved_within(p, *r, 1e-7);
  CHECK(k.cone_s <= 1e-12);
  CHECK(k.cone_z <= 1e-12);
  // Same answer without the dense-column border.
  Settings plain = kkt;
  plain.dense_columns = false;
  Solver other(plain);
  auto r2 = other.solve(p);
  REQUIRE(r2.has_value());
  CHECK(r2->status == Status::kSolved);
  CHECK(r2->pcost == doctest::Approx(r->pcost).epsilon(1e-7));
}

// Centrality correctors: the same optimum (KKT-checked), in fewer iterations than plain
// Mehrotra on this structure (measured 36 -> 30 at 10K triangles, 28 -> 24 here).
TEST_CASE("ipm.synthetic.centrality_correctors_shorten_the_run") {
  bench::SyntheticSettings ss;
  ss.triangles = 2000;
  const Problem p = bench::make_synthetic_socp(ss);
  Settings plain;
  plain.max_correctors = 0;
  Settings corrected;
  REQUIRE(corrected.max_correctors >= 1);
  auto r0 = Solver(plain).solve(p);
  auto r1 = Solver(corrected).solve(p);
  REQUIRE(r0.has_value());
  REQUIRE(r1.has_value());
  REQUIRE(r0->status == Status::kSolved);
  REQUIRE(r1->status == Status::kSolved);
  test::check_solved_within(p, *r1, 1e-7);
  CHECK(r1->pcost == doctest::Approx(r0->pcost).epsilon(1e-7));
  MESSAGE("iterations: plain " << r0->iterations << ", with correctors " << r1->iterations);
  CHECK(r1->iterations < r0->iterations);
}

// At tolerance 1e-4 the refinement stops at 1e-8 (Settings::refine_tol_factor 1e-4) instead of
// the fixed 1e-10: fewer sparse solves, and the result still meets the 1e-4 rules by an
// independent KKT check of the returned point.
TEST_CASE("ipm.synthetic.refinement_follows_loose_stopping_rules") {
  bench::SyntheticSettings ss;
  ss.triangles = 2000;
  const Problem p = bench::make_synthetic_socp(ss);
  Settings loose;
  loose.tol_gap_abs = loose.tol_gap_rel = loose.tol_feas = 1e-4;
  Settings fixed = loose;
  fixed.refine_tol_factor = 0;
  auto ra = Solver(loose).solve(p);
  auto rb = Solver(fixed).solve(p);
  REQUIRE(ra.has_value());
  REQUIRE(rb.has_value());
  REQUIRE(ra->status == Status::kSolved);
  REQUIRE(rb->status == Status::kSolved);
  MESSAGE("sparse solves: fixed " << rb->timings.sparse_solves << ", loose "
                                  << ra->timings.sparse_solves);
  CHECK(ra->timings.sparse_solves < rb->timings.sparse_solves);
  const auto k = test::check_solved_within(p, *ra, 1e-4);
  CHECK(k.cone_s <= 1e-12);
  CHECK(k.cone_z <= 1e-12);
  CHECK(ra->pcost == doctest::Approx(rb->pcost).epsilon(1e-3));
  Settings bad;
  bad.refine_tol_factor = -1;
  CHECK_FALSE(bad.validate().has_value());
}

TEST_CASE("ipm.synthetic.dense_column_with_equalities") {
  const Settings kkt = test::kkt_method_subcase();
  // min t + q'x  s.t. (t + 2, x_i - x_{i+1} - d_i, x_i) in Q^3 for all i,  sum x = 1, x_0 = x_5.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int c = 120, n = c + 1, t = c;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3 * c, n), A = Eigen::MatrixXd::Zero(2, n);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(3 * c), q = Eigen::VectorXd::Zero(n), b(2);
  for (int i = 0; i < c; ++i) {
    G(3 * i, t) = -1.0;
    h[3 * i] = 2.0;
    G(3 * i + 1, i) = -1.0;
    G(3 * i + 1, (i + 1) % c) = 1.0;
    h[3 * i + 1] = -U(rng);
    G(3 * i + 2, i) = -1.0;
    q[i] = 0.3 * U(rng) / c;
  }
  q[t] = 1.0;
  A.row(0).head(c).setOnes();
  A(1, 0) = 1.0;
  A(1, 5) = -1.0;
  b << 1.0, 0.0;
  const Problem p =
      test::make_problem(Eigen::MatrixXd(), q, G, h, ConeDims{0, std::vector<int>(c, 3)}, A, b);
  Solver solver(kkt);
  auto r = solver.solve(p);
  REQUIRE(r.has_value());
  REQUIRE(r->status == Status::kSolved);
  CHECK(r->num_dense_columns == 1);
  const auto k = test::check_kkt(p, *r);
  CHECK(k.eqres <= 1e-8);
  CHECK(k.pres <= 1e-7);
  CHECK(k.dres <= 1e-7);
  CHECK(k.gap <= 1e-7 * (1.0 + std::abs(k.pcost)));
  Settings plain = kkt;
  plain.dense_columns = false;
  Solver other(plain);
  auto r2 = other.solve(p);
  REQUIRE(r2.has_value());
  CHECK(r2->pcost == doctest::Approx(r->pcost).epsilon(1e-7));
}

TEST_CASE("ipm.synthetic.kkt_methods_agree") {
  // The quasidefinite (MUMPS; ours through kAuto) and normal-equation (CHOLMOD) paths solve
  // the same Newton systems: same optimum, same iterate up to the solve accuracy; kAuto's
  // choice is reported.
  bench::SyntheticSettings ss;
  ss.triangles = 3000;
  const Problem p = bench::make_synthetic_socp(ss);
  Settings sc, sm, sa;
  sa.quasidefinite_min_size = 0;
  sc.kkt_method = KktMethod::kNormalCholmod;
  sm.kkt_method = KktMethod::kQuasidefiniteMumps;
  Solver c(sc), m(sm), a(sa);
  auto rc = c.solve(p);
  auto rm = m.solve(p);
  auto ra = a.solve(p);
  REQUIRE(rc.has_value());
  REQUIRE(rm.has_value());
  REQUIRE(ra.has_value());
  REQUIRE(rc->status == Status::kSolved);
  REQUIRE(rm->status == Status::kSolved);
  CHECK(rc->kkt_method == KktMethod::kNormalCholmod);
  CHECK(rm->kkt_method == KktMethod::kQuasidefiniteMumps);
  CHECK(rc->num_unreduced_rows == 0);
  CHECK(rm->num_unreduced_rows == p.cones.nonneg / 2);  // the ± rows of each vertex: one group
  CHECK(ra->kkt_method == KktMethod::kQuasidefiniteSupernodal);  // kAuto with row groups
  CHECK(ra->pcost == doctest::Approx(rc->pcost).epsilon(1e-7));
  CHECK(std::abs(ra->iterations - rc->iterations) <= 2);
  CHECK((ra->x - rc->x).lpNorm<Eigen::Infinity>() <=
        1e-4 * (1.0 + rc->x.lpNorm<Eigen::Infinity>()));
  Settings sa0;
  sa0.quasidefinite_min_size = 1000000;
  auto ra0 = Solver(sa0).solve(p);
  REQUIRE(ra0.has_value());
  CHECK(ra0->kkt_method == KktMethod::kNormalCholmod);  // kAuto below quasidefinite_min_size
  CHECK(rm->pcost == doctest::Approx(rc->pcost).epsilon(1e-7));
  CHECK(std::abs(rm->iterations - rc->iterations) <= 2);
  const double xs = 1.0 + rc->x.lpNorm<Eigen::Infinity>();
  CHECK((rm->x - rc->x).lpNorm<Eigen::Infinity>() <= 1e-4 * xs);
  test::check_solved_within(p, *rm, 1e-7);
}

}  // namespace
}  // namespace bdflat::ipm
