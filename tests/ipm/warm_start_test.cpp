// ipm::Solver::set_warm_start: the next solve starts from a blend of a previous solution and
// the cold start point. Checked on the V1-shaped synthetic SOCP: a warm solve of a perturbed
// problem (other curvature targets, so other h) reaches the cold solve's optimum by independent
// KKT conditions in fewer iterations, with and without equilibration (the warm point is mapped
// into the equilibrated units); the warm start is used once; a point of another size is
// ignored (the cold iterates exactly); weights outside (0, 1) are refused.
#include <doctest/doctest.h>

#include <cmath>

#include "bench/synthetic_socp.h"
#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

Problem synthetic(double target_scale, int32_t triangles = 800) {
  bench::SyntheticSettings ss;
  ss.triangles = triangles;
  ss.target_scale = target_scale;
  return bench::make_synthetic_socp(ss);
}

void check_optimal(const Problem& p, const Result& r, double pcost) {
  REQUIRE(r.status == Status::kSolved);
  const auto k = test::check_kkt(p, r);
  const double scale = 1.0 + r.x.lpNorm<Eigen::Infinity>() + r.z.lpNorm<Eigen::Infinity>();
  CHECK(k.pres <= 1e-7 * scale);
  CHECK(k.dres <= 1e-7 * scale);
  CHECK(k.cone_s <= 1e-12);
  CHECK(k.cone_z <= 1e-12);
  CHECK(k.pcost == doctest::Approx(pcost).epsilon(1e-6));
}

TEST_CASE("ipm.warm_start.perturbed_problem") {
  Settings s;
  SUBCASE("plain") {}
  SUBCASE("equilibrated") { s.equilibrate_passes = 10; }
  const Problem p = synthetic(0.05), p2 = synthetic(0.045);
  REQUIRE(p2.same_pattern(p));
  Solver cold(s);
  auto r = cold.solve(p);
  REQUIRE(r);
  REQUIRE(r->status == Status::kSolved);
  auto rc = cold.solve(p2);
  REQUIRE(rc);
  const double pcost = test::check_kkt(p2, *rc).pcost;  // the cold optimum, KKT-checked:
  check_optimal(p2, *rc, pcost);

  Solver warm(s);
  REQUIRE(warm.solve(p));
  CHECK(!warm.set_warm_start(*r, 0.0));
  CHECK(!warm.set_warm_start(*r, 1.0));
  CHECK(!warm.set_warm_start(*r, NAN));
  REQUIRE(warm.set_warm_start(*r, 0.99));
  auto rw = warm.solve(p2);
  REQUIRE(rw);
  check_optimal(p2, *rw, pcost);
  CAPTURE(rc->iterations);
  CAPTURE(rw->iterations);
  CHECK(rw->iterations < rc->iterations);
  // Used once: the next solve is cold again and repeats the cold run.
  auto again = warm.solve(p2);
  REQUIRE(again);
  CHECK(again->iterations == rc->iterations);
  CHECK(again->x == rc->x);
}

TEST_CASE("ipm.warm_start.other_size_is_ignored") {
  const Problem p = synthetic(0.05), small = synthetic(0.05, 200);
  Solver a;
  auto rs = a.solve(small);
  REQUIRE(rs);
  auto rc = a.solve(p);
  REQUIRE(rc);
  Solver b;
  REQUIRE(b.set_warm_start(*rs, 0.9));
  auto rw = b.solve(p);
  REQUIRE(rw);
  CHECK(rw->iterations == rc->iterations);
  CHECK(rw->x == rc->x);
}

}  // namespace
}  // namespace bdflat::ipm
