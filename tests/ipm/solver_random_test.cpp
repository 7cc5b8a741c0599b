// ipm::Solver on seeded random feasible SOCPs / QPs, checked by KKT conditions computed
// independently here (dense Eigen): primal/dual residuals, cone membership of s and z,
// complementarity and duality gap. Also: dense-column handling vs none, analysis reuse
// across solves with new values, and bit-identical results at 1 and 2 threads.
#include <doctest/doctest.h>

#include <random>
#include <string>

#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

void check_optimal(const Problem& p, const Result& r, double tol) {
  REQUIRE(r.status == Status::kSolved);
  const auto k = test::check_kkt(p, r);
  const double scale =
      1.0 + std::max({p.h.lpNorm<Eigen::Infinity>(), p.q.lpNorm<Eigen::Infinity>(),
                      r.x.lpNorm<Eigen::Infinity>(), r.z.lpNorm<Eigen::Infinity>()});
  CHECK(k.pres <= tol * scale);
  CHECK(k.eqres <= tol * scale);
  CHECK(k.dres <= tol * scale);
  CHECK(k.cone_s <= 1e-12 * scale);
  CHECK(k.cone_z <= 1e-12 * scale);
  CHECK(k.compl_ <= 10 * tol * scale * (1.0 + std::abs(k.pcost)));
  CHECK(k.gap <= 10 * tol * (1.0 + std::abs(k.pcost)));
  CHECK(r.pcost == doctest::Approx(k.pcost).epsilon(1e-9));
}

TEST_CASE("ipm.random.feasible_socp_kkt") {
  const Settings kkt = test::kkt_method_subcase();
  for (unsigned seed = 1; seed <= 12; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    const bool with_P = seed % 3 == 0;
    const int p = seed % 4 == 1 ? 2 : 0;
    const Problem prob = test::random_socp(12, 5, {3, 3, 4, 2, 3, 6}, p, with_P, 0.3, rng);
    Solver solver(kkt);
    auto r = solver.solve(prob);
    REQUIRE(r.has_value());
    check_optimal(prob, *r, 1e-7);
    CHECK(r->iterations <= 40);
  }
}

// Both start-point rules (Settings::start_point) reach the same KKT-certified optimum; a
// problem whose least-squares points are s = z = 0 (h = 0, q = 0: s'z = 0) takes the unit
// shift inside kBalanced and is still solved.
TEST_CASE("ipm.random.start_points_reach_the_same_optimum") {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed + 40);
    const Problem prob = test::random_socp(10, 4, {3, 4, 3, 5}, seed % 2, seed % 3 == 0, 0.3, rng);
    Settings balanced, unit;
    balanced.start_point = StartPoint::kBalanced;
    unit.start_point = StartPoint::kUnitShift;
    auto rb = Solver(balanced).solve(prob);
    auto ru = Solver(unit).solve(prob);
    REQUIRE(rb.has_value());
    REQUIRE(ru.has_value());
    check_optimal(prob, *rb, 1e-7);
    check_optimal(prob, *ru, 1e-7);
    CHECK(rb->pcost == doctest::Approx(ru->pcost).epsilon(1e-6));
  }
  const int n = 5;
  const Eigen::MatrixXd G = -Eigen::MatrixXd::Identity(n, n);
  const Problem zero = test::make_problem(Eigen::MatrixXd(), Eigen::VectorXd::Zero(n), G,
                                          Eigen::VectorXd::Zero(n), ConeDims{2, {3}});
  auto r = Solver().solve(zero);
  REQUIRE(r.has_value());
  CHECK(r->status == Status::kSolved);
  CHECK(std::abs(r->pcost) <= 1e-8);
  CHECK(test::cone_violation(zero.cones, r->s) <= 1e-12);
  CHECK(std::string(to_string(StartPoint::kBalanced)) == "balanced");
  CHECK(std::string(to_string(StartPoint::kUnitShift)) == "unit_shift");
}

TEST_CASE("ipm.random.infeasible_and_unbounded_twins") {
  const Settings kkt = test::kkt_method_subcase();
  std::mt19937 rng(99);
  Problem base = test::random_socp(8, 4, {3, 3}, 0, false, 0.4, rng);
  SUBCASE("primal infeasible: add x0 >= h and -x0 >= h' with an empty intersection") {
    Eigen::MatrixXd G = Eigen::MatrixXd(base.G);
    Eigen::MatrixXd G2(G.rows() + 2, G.cols());
    G2 << Eigen::MatrixXd::Zero(2, G.cols()), G;
    G2(0, 0) = -1.0;  // -x0 + s = -5  -> x0 >= 5
    G2(1, 0) = 1.0;   //  x0 + s = 4   -> x0 <= 4
    Eigen::VectorXd h2(G2.rows());
    h2 << -5.0, 4.0, base.h;
    ConeDims K{base.cones.nonneg + 2, base.cones.soc};
    const Problem p = test::make_problem(Eigen::MatrixXd(), base.q, G2, h2, K);
    Solver solver(kkt);
    auto r = solver.solve(p);
    REQUIRE(r.has_value());
    REQUIRE(r->status == Status::kPrimalInfeasible);
    CHECK(p.h.dot(r->z) == doctest::Approx(-1.0));
    CHECK((Eigen::MatrixXd(p.G).transpose() * r->z).lpNorm<Eigen::Infinity>() < 1e-7);
    CHECK(test::cone_violation(p.cones, r->z) < 1e-9);
  }
  SUBCASE("dual infeasible: a new variable with negative cost that no constraint bounds") {
    Eigen::MatrixXd G = Eigen::MatrixXd(base.G);
    Eigen::MatrixXd G2 = Eigen::MatrixXd::Zero(G.rows() + 1, G.cols() + 1);
    G2.block(1, 0, G.rows(), G.cols()) = G;
    G2(0, G.cols()) = -1.0;  // x_new >= 0 only
    Eigen::VectorXd h2(G2.rows()), q2(base.q.size() + 1);
    h2 << 0.0, base.h;
    q2 << base.q, -1.0;
    ConeDims K{base.cones.nonneg + 1, base.cones.soc};
    const Problem p = test::make_problem(Eigen::MatrixXd(), q2, G2, h2, K);
    Solver solver(kkt);
    auto r = solver.solve(p);
    REQUIRE(r.has_value());
    REQUIRE(r->status == Status::kDualInfeasible);
    CHECK(p.q.dot(r->x) == doctest::Approx(-1.0));
    const Eigen::VectorXd gs = Eigen::MatrixXd(p.G) * r->x + r->s;
    CHECK(gs.lpNorm<Eigen::Infinity>() < 1e-7);
    CHECK(test::cone_violation(p.cones, r->s) < 1e-9);
  }
}

// Variables (x_1..x_k, t): min t + q'x  s.t. per cone i (t + 2, B_i x - d_i) in Q^3, so t
// appears in every cone (a dense column); t >= max |x_j| - 3 keeps it bounded.
Problem dense_column_problem(int cones, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int n = cones + 1, t = cones;
  std::vector<Eigen::Triplet<double, int32_t>> g;
  Eigen::VectorXd h = Eigen::VectorXd::Zero(3 * cones), q = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < cones; ++i) {
    const int j0 = i, j1 = (i + 1) % cones;
    g.emplace_back(3 * i, t, -1.0);
    h[3 * i] = 2.0;
    g.emplace_back(3 * i + 1, j0, -1.0);
    g.emplace_back(3 * i + 1, j1, 0.5 * U(rng));
    g.emplace_back(3 * i + 2, j1, -1.0);
    h[3 * i + 1] = U(rng);
    h[3 * i + 2] = U(rng);
    q[i] = 0.5 * U(rng) / cones;  // sum |q| < 1 <= cost of t: bounded
  }
  q[t] = 1.0;
  Problem p;
  p.G.resize(3 * cones, n);
  p.G.setFromTriplets(g.begin(), g.end());
  p.G.makeCompressed();
  p.h = h;
  p.q = q;
  p.P.resize(n, n);
  p.A.resize(0, n);
  p.b.resize(0);
  p.cones.soc.assign(static_cast<size_t>(cones), 3);
  return p;
}

TEST_CASE("ipm.random.dense_column_matches_plain") {
  const Settings kkt = test::kkt_method_subcase();
  std::mt19937 rng(5);
  const Problem p = dense_column_problem(300, rng);
  Settings with = kkt, without = kkt;
  without.dense_columns = false;
  Solver a(with), b(without);
  auto ra = a.solve(p);
  auto rb = b.solve(p);
  REQUIRE(ra.has_value());
  REQUIRE(rb.has_value());
  CHECK(ra->num_dense_columns == 1);
  CHECK(rb->num_dense_columns == 0);
  check_optimal(p, *ra, 1e-7);
  check_optimal(p, *rb, 1e-7);
  CHECK(ra->pcost == doctest::Approx(rb->pcost).epsilon(1e-7));
  CHECK((ra->x - rb->x).lpNorm<Eigen::Infinity>() < 1e-5 * (1.0 + rb->x.lpNorm<Eigen::Infinity>()));
}

TEST_CASE("ipm.random.second_solve_reuses_analysis") {
  const Settings kkt = test::kkt_method_subcase();
  std::mt19937 rng(11);
  Problem p = dense_column_problem(200, rng);
  Solver solver(kkt);
  auto r1 = solver.solve(p);
  REQUIRE(r1.has_value());
  CHECK(r1->timings.analyses == 1);
  // New values, same pattern (as in the SCP loop).
  for (int k = 0; k < p.G.nonZeros(); ++k) p.G.valuePtr()[k] *= 1.0 + 0.1 * std::sin(k);
  p.h *= 1.3;
  auto r2 = solver.solve(p);
  REQUIRE(r2.has_value());
  CHECK(r2->timings.analyses == 0);
  CHECK(r2->timings.total_analyses == 1);
  CHECK(solver.num_analyses() == 1);
  check_optimal(p, *r2, 1e-7);
  // The reused solver gives exactly what a fresh solver gives.
  Solver fresh(kkt);
  auto r3 = fresh.solve(p);
  REQUIRE(r3.has_value());
  CHECK(r3->iterations == r2->iterations);
  CHECK((r3->x - r2->x).lpNorm<Eigen::Infinity>() == 0.0);
  // A different pattern triggers a new analysis.
  std::mt19937 rng2(12);
  auto r4 = solver.solve(dense_column_problem(150, rng2));
  REQUIRE(r4.has_value());
  CHECK(r4->timings.analyses == 1);
  CHECK(solver.num_analyses() == 2);
}

TEST_CASE("ipm.random.thread_count_invariance") {
  const Settings kkt = test::kkt_method_subcase();
  // Large enough (> kernels::kSerialThreshold cones) for the parallel loops to split.
  std::mt19937 rng(3);
  const Problem p = dense_column_problem(6000, rng);
  Settings s1 = kkt, s2 = kkt;
  s1.num_threads = 1;
  s2.num_threads = 2;
  Solver a(s1), b(s2);
  auto ra = a.solve(p);
  auto rb = b.solve(p);
  REQUIRE(ra.has_value());
  REQUIRE(rb.has_value());
  CHECK(ra->status == Status::kSolved);
  CHECK(ra->iterations == rb->iterations);
  CHECK((ra->x - rb->x).lpNorm<Eigen::Infinity>() == 0.0);
  CHECK((ra->z - rb->z).lpNorm<Eigen::Infinity>() == 0.0);
}

}  // namespace
}  // namespace bdflat::ipm

namespace bdflat::ipm {
namespace {

TEST_CASE("ipm.random.set_stopping_rules_keeps_analysis") {
  std::mt19937 rng(21);
  const Problem prob = test::random_socp(30, 10, {3, 3, 4, 3, 5}, 1, false, 0.3, rng);
  Settings loose;
  loose.tol_gap_abs = loose.tol_gap_rel = loose.tol_feas = 1e-3;
  Solver solver(loose);
  auto r1 = solver.solve(prob);
  REQUIRE(r1.has_value());
  REQUIRE(r1->status == Status::kSolved);
  CHECK(r1->timings.analyses == 1);
  Settings tight;                                     // defaults: 1e-8
  tight.kkt_method = KktMethod::kQuasidefiniteMumps;  // not a stopping rule: ignored
  REQUIRE(solver.set_stopping_rules(tight));
  CHECK(solver.settings().tol_gap_rel == 1e-8);
  CHECK(solver.settings().kkt_method == KktMethod::kAuto);
  auto r2 = solver.solve(prob);
  REQUIRE(r2.has_value());
  CHECK(r2->timings.analyses == 0);  // same pattern, analysis reused
  check_optimal(prob, *r2, 1e-7);
  CHECK(r2->iterations > r1->iterations);
  Settings bad;
  bad.max_iter = 0;
  CHECK_FALSE(solver.set_stopping_rules(bad));
}

}  // namespace
}  // namespace bdflat::ipm
