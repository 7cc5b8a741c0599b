// ipm::Solver on problems with analytic optima, and infeasible / unbounded twins with
// certificate checks.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test::make_problem;

Result solve_ok(const Problem& p, Settings s = {}) {
  if (std::getenv("IPM_VERBOSE")) s.verbosity = 1;
  Solver solver(s);
  auto r = solver.solve(p);
  REQUIRE(r.has_value());
  return std::move(r.value());
}

TEST_CASE("ipm.known.lp") {
  const Settings kkt = test::kkt_method_subcase();
  // min -x1 - x2  s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, x >= 0  ->  x = (8/5, 6/5), f = -14/5.
  MatrixXd G(4, 2);
  G << 1, 2, 3, 1, -1, 0, 0, -1;
  VectorXd h(4), q(2);
  h << 4, 6, 0, 0;
  q << -1, -1;
  const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{4, {}});
  const Result r = solve_ok(p, kkt);
  CHECK(r.status == Status::kSolved);
  CHECK(r.x[0] == doctest::Approx(1.6).epsilon(1e-7));
  CHECK(r.x[1] == doctest::Approx(1.2).epsilon(1e-7));
  CHECK(r.pcost == doctest::Approx(-2.8).epsilon(1e-8));
  const auto k = test::check_kkt(p, r);
  CHECK(k.pres < 1e-7);
  CHECK(k.dres < 1e-7);
  CHECK(k.cone_z < 1e-9);
  CHECK(r.iterations < 20);
}

TEST_CASE("ipm.known.soc_projection") {
  const Settings kkt = test::kkt_method_subcase();
  // min t s.t. (t, x - a) in Q^4, x in Q^3: t* = dist(a, Q^3).
  VectorXd a(3);
  a << 0.5, 2.0, -1.0;  // ||a1|| = sqrt5 > a0: projection ((a0 + |a1|)/2)(1, a1/|a1|)
  const double na = a.tail(2).norm();
  VectorXd proj(3);
  proj << 1.0, a[1] / na, a[2] / na;
  proj *= 0.5 * (a[0] + na);
  MatrixXd G = MatrixXd::Zero(7, 4);  // variables (t, x0, x1, x2)
  VectorXd h = VectorXd::Zero(7), q = VectorXd::Zero(4);
  q[0] = 1.0;
  G(0, 0) = -1.0;
  for (int i = 0; i < 3; ++i) {
    G(1 + i, 1 + i) = -1.0;
    h[1 + i] = -a[i];
    G(4 + i, 1 + i) = -1.0;
  }
  const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{0, {4, 3}});
  const Result r = solve_ok(p, kkt);
  CHECK(r.status == Status::kSolved);
  CHECK(r.pcost == doctest::Approx((a - proj).norm()).epsilon(1e-7));
  for (int i = 0; i < 3; ++i) CHECK(r.x[1 + i] == doctest::Approx(proj[i]).epsilon(1e-6));
}

TEST_CASE("ipm.known.min_norm_equality") {
  const Settings kkt = test::kkt_method_subcase();
  // min ||x|| s.t. a'x = 1: x* = a/||a||^2, value 1/||a||. Variables (t, x).
  VectorXd a(4);
  a << 1.0, -2.0, 0.5, 3.0;
  MatrixXd G = -MatrixXd::Identity(5, 5);
  MatrixXd A = MatrixXd::Zero(1, 5);
  A.block(0, 1, 1, 4) = a.transpose();
  VectorXd b = VectorXd::Ones(1), q = VectorXd::Zero(5);
  q[0] = 1.0;
  const Problem p = make_problem(MatrixXd(), q, G, VectorXd::Zero(5), ConeDims{0, {5}}, A, b);
  const Result r = solve_ok(p, kkt);
  CHECK(r.status == Status::kSolved);
  CHECK(r.pcost == doctest::Approx(1.0 / a.norm()).epsilon(1e-7));
  for (int i = 0; i < 4; ++i)
    CHECK(r.x[1 + i] == doctest::Approx(a[i] / a.squaredNorm()).epsilon(1e-6));
  const auto k = test::check_kkt(p, r);
  CHECK(k.eqres < 1e-8);
  CHECK(k.dres < 1e-7);
}

TEST_CASE("ipm.known.qp") {
  const Settings kkt = test::kkt_method_subcase();
  // min (x1-1)^2 + (x2-2)^2 - 5 s.t. x1 + x2 <= 1: x = (0, 1), value -3.
  MatrixXd P = 2.0 * MatrixXd::Identity(2, 2);
  VectorXd q(2);
  q << -2, -4;
  MatrixXd G(1, 2);
  G << 1, 1;
  const Problem p = make_problem(P, q, G, VectorXd::Ones(1), ConeDims{1, {}});
  const Result r = solve_ok(p, kkt);
  CHECK(r.status == Status::kSolved);
  CHECK(r.x[0] == doctest::Approx(0.0).epsilon(1e-7).scale(1.0));
  CHECK(r.x[1] == doctest::Approx(1.0).epsilon(1e-7));
  CHECK(r.pcost == doctest::Approx(-3.0).epsilon(1e-8));
  CHECK(r.z[0] == doctest::Approx(2.0).epsilon(1e-6));
}

TEST_CASE("ipm.known.primal_infeasible") {
  const Settings kkt = test::kkt_method_subcase();
  // x >= 1 and x <= 0 (LP) ; and |x| <= 1 with x >= 2 (SOC twin).
  SUBCASE("lp") {
    MatrixXd G(2, 1);
    G << -1, 1;
    VectorXd h(2), q(1);
    h << -1, 0;
    q << 1;
    const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{2, {}});
    const Result r = solve_ok(p, kkt);
    REQUIRE(r.status == Status::kPrimalInfeasible);
    CHECK(p.h.dot(r.z) == doctest::Approx(-1.0));
    CHECK((MatrixXd(p.G).transpose() * r.z).norm() < 1e-7);
    CHECK(test::cone_violation(p.cones, r.z) < 1e-9);
  }
  SUBCASE("soc") {
    MatrixXd G(3, 1);  // rows: x >= 2 (orthant), (1, x) in Q^2
    G << -1, 0, -1;
    VectorXd h(3), q(1);
    h << -2, 1, 0;
    q << 1;
    const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{1, {2}});
    const Result r = solve_ok(p, kkt);
    REQUIRE(r.status == Status::kPrimalInfeasible);
    CHECK(p.h.dot(r.z) == doctest::Approx(-1.0));
    CHECK((MatrixXd(p.G).transpose() * r.z).norm() < 1e-7);
    CHECK(test::cone_violation(p.cones, r.z) < 1e-9);
  }
}

TEST_CASE("ipm.known.dual_infeasible") {
  const Settings kkt = test::kkt_method_subcase();
  // min -x1 s.t. x >= 0, (x1 + 1, x2) in Q^2 ... unbounded along x1.
  MatrixXd G(4, 2);
  G << -1, 0, 0, -1, -1, 0, 0, -1;
  VectorXd h(4), q(2);
  h << 0, 0, 1, 0;
  q << -1, 0;
  const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{2, {2}});
  const Result r = solve_ok(p, kkt);
  REQUIRE(r.status == Status::kDualInfeasible);
  CHECK(p.q.dot(r.x) == doctest::Approx(-1.0));
  const VectorXd gs = MatrixXd(p.G) * r.x + r.s;
  CHECK(gs.norm() < 1e-7);
  CHECK(test::cone_violation(p.cones, r.s) < 1e-9);
}

TEST_CASE("ipm.known.degenerate") {
  const Settings kkt = test::kkt_method_subcase();
  SUBCASE("duplicate constraints and a free variable that only appears in the objective at 0") {
    // min x1 s.t. x1 >= 1 (twice), x2 unused: optimum 1, x2 arbitrary (only delta regularizes it).
    MatrixXd G(2, 2);
    G << -1, 0, -1, 0;
    VectorXd h(2), q(2);
    h << -1, -1;
    q << 1, 0;
    const Result r = solve_ok(make_problem(MatrixXd(), q, G, h, ConeDims{2, {}}), kkt);
    CHECK(r.status == Status::kSolved);
    CHECK(r.pcost == doctest::Approx(1.0).epsilon(1e-8));
  }
  SUBCASE("optimum at the SOC apex") {
    // min t s.t. (t, x) in Q^3, (t, x) with x = 0 forced by equalities: optimum 0.
    MatrixXd G = -MatrixXd::Identity(3, 3);
    MatrixXd A(2, 3);
    A << 0, 1, 0, 0, 0, 1;
    VectorXd q = VectorXd::Zero(3);
    q[0] = 1.0;
    const Result r = solve_ok(
        make_problem(MatrixXd(), q, G, VectorXd::Zero(3), ConeDims{0, {3}}, A, VectorXd::Zero(2)),
        kkt);
    CHECK((r.status == Status::kSolved || r.status == Status::kAlmostSolved));
    CHECK(std::abs(r.pcost) < 1e-6);
  }
}

TEST_CASE("ipm.known.uncompressed_input") {
  const Settings kkt = test::kkt_method_subcase();
  // Same LP as ipm.known.lp, with G left in Eigen's uncompressed mode.
  Problem p;
  p.G.resize(4, 2);
  p.G.reserve(Eigen::VectorXi::Constant(2, 4));
  const double g[4][2] = {{1, 2}, {3, 1}, {-1, 0}, {0, -1}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (g[i][j] != 0.0) p.G.insert(i, j) = g[i][j];
    }
  }
  REQUIRE_FALSE(p.G.isCompressed());
  p.h = VectorXd(4);
  p.h << 4, 6, 0, 0;
  p.q = VectorXd::Constant(2, -1.0);
  p.P.resize(2, 2);
  p.A.resize(0, 2);
  p.b.resize(0);
  p.cones.nonneg = 4;
  const Result r = solve_ok(p, kkt);
  CHECK(r.status == Status::kSolved);
  CHECK(r.pcost == doctest::Approx(-2.8).epsilon(1e-8));
}

TEST_CASE("ipm.known.invalid_input") {
  Problem p = make_problem(MatrixXd(), VectorXd::Ones(2), MatrixXd::Identity(3, 2),
                           VectorXd::Ones(3), ConeDims{2, {}});
  Solver solver;
  auto r = solver.solve(p);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().message.find("cone dimensions") != std::string::npos);
  Settings s;
  s.max_step_fraction = 1.5;
  Solver bad(s);
  auto r2 = bad.solve(p);
  REQUIRE_FALSE(r2.has_value());
  CHECK(r2.error().message.find("max_step_fraction") != std::string::npos);
}

TEST_CASE("ipm.dense_border_limit_is_a_clear_error") {
  // 20 equality rows form a dense KKT border of about 8·(3·40·20 + 3·20²) bytes (28 KiB): with
  // a 10 KiB limit setup() refuses the problem with the counts and the setting named, before
  // allocating it; with the default limit the same problem is solved.
  std::mt19937 rng(7);
  const Problem p = test::random_socp(40, 40, {3, 3}, 20, false, 0.1, rng);
  Settings s;
  s.max_dense_border_mib = 0.01;
  Solver small(s);
  auto r = small.solve(p);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().message.find("20 equality rows") != std::string::npos);
  CHECK(r.error().message.find("max_dense_border_mib") != std::string::npos);
  Solver solver;
  auto ok = solver.solve(p);
  REQUIRE(ok);
  CHECK(ok->status == Status::kSolved);
  s.max_dense_border_mib = 0.0;
  CHECK_FALSE(s.validate().has_value());
}

TEST_CASE("ipm.large_cone_block_is_a_clear_error") {
  // One SOC of dimension 400 over 400 variables: its dense block needs 8·(400·400 +
  // 3·400·401/2) bytes (~3 MiB); with a 1 MiB limit setup() names the cone and the setting
  // instead of allocating it, and with the default limit the same problem is solved.
  std::mt19937 rng(11);
  const Problem p = test::random_socp(400, 0, {400}, 0, false, 1.0, rng);
  Settings s;
  s.max_dense_border_mib = 1;
  Solver small(s);
  auto r = small.solve(p);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error().code == bdflat::ErrorCode::kInvalidArgument);
  CHECK(r.error().message.find("second-order cone 0") != std::string::npos);
  CHECK(r.error().message.find("couples 400 variables") != std::string::npos);
  CHECK(r.error().message.find("max_dense_border_mib") != std::string::npos);
  Solver solver;
  auto ok = solver.solve(p);
  REQUIRE(ok);
  CHECK(ok->status == Status::kSolved);
}

TEST_CASE("ipm.should_stop_ends_the_solve") {
  // The LP of ipm.known.lp; the hook is asked once per iteration and answers true on its
  // third call: the solve ends there as kMaxTime with the hook named, not solved.
  MatrixXd G(4, 2);
  G << 1, 2, 3, 1, -1, 0, 0, -1;
  VectorXd h(4), q(2);
  h << 4, 6, 0, 0;
  q << -1, -1;
  const Problem p = make_problem(MatrixXd(), q, G, h, ConeDims{4, {}});
  int calls = 0;
  Settings s;
  s.should_stop = [&calls] { return ++calls >= 3; };
  const Result r = solve_ok(p, s);
  CHECK(r.status == Status::kMaxTime);
  CHECK(r.message == "stopped by should_stop");
  CHECK(calls == 3);
  CHECK(r.iterations <= 3);
  SUBCASE("set_stopping_rules carries the hook") {
    Solver solver;
    calls = 0;
    REQUIRE(solver.set_stopping_rules(s));
    auto again = solver.solve(p);
    REQUIRE(again);
    CHECK(again->status == Status::kMaxTime);
    CHECK(calls == 3);
  }
}

}  // namespace
}  // namespace bdflat::ipm
