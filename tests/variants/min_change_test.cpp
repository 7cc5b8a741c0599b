// The minimal-change subproblem of the SCP endgame (BuilderSettings::min_change): its rows
// |x − s·x_l| ≤ d·x_l, |s − 1| ≤ d, and its optimum against an independent LP answer. With
// one constrained vertex v and no active bound, min ‖y‖∞ s.t. a·y = r (y = relative edge
// change, a_e = e_e·∂K_v/∂e_e) has the value |r|/‖a‖₁ (Hölder; the scale s does not change K
// since a·1 = 0, so it does not lower the optimum); a is taken by central finite differences
// of curvature::gaussian_curvature here, not from the builder's Jacobian.
#include <doctest/doctest.h>

#include <cmath>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

struct OneVertex : testing::BumpyDisk {
  OneVertex() : BumpyDisk(0.4) {}
  static constexpr mesh::Index kV = 12;  // the centre of the 5 x 5 grid
  variants::BuilderInput input(double dk) const {
    return testing::one_vertex_input(topo, e0, kV, dk);
  }
  double a_norm1() const { return testing::log_curvature_gradient(topo, e0, kV).lpNorm<1>(); }
};

}  // namespace

TEST_CASE("variants.min_change.settings_and_rows") {
  OneVertex d;
  CHECK(!variants::BuilderSettings{.hard_curvature = true, .min_change = true}.validate());
  CHECK(!variants::BuilderSettings{.min_change = true, .min_change_lambda = 0.0}.validate());
  auto plain = variants::ProblemBuilder::create(d.input(0.01), {.variant = Variant::kV3});
  auto b = variants::ProblemBuilder::create(d.input(0.01),
                                            {.variant = Variant::kV3, .min_change = true});
  REQUIRE(plain);
  REQUIRE(b);
  CHECK(!plain->has_min_change());
  REQUIRE(b->has_min_change());
  const int32_t ne = d.topo.num_edges;
  CHECK(b->problem().cones.nonneg == plain->problem().cones.nonneg + 2 * ne + 2);
  CHECK(b->layout().num_variables == plain->layout().num_variables + 2);
  REQUIRE(b->linearize(d.e0));
  const ipm::Problem p1 = b->problem();
  // At x = 1.1·x(e_l), s = 1.05, d = 0.3 the slacks are s·x_l + d·x_l − x = 0.25·x_l and
  // x − s·x_l + d·x_l = 0.35·x_l; of |s − 1| ≤ d: 0.25 and 0.35.
  Eigen::VectorXd x = b->point_at(1.1 * d.e0);
  CHECK(b->point_at(d.e0)[b->layout().s] == 1.0);
  x[b->layout().d] = 0.3;
  x[b->layout().s] = 1.05;
  const Eigen::VectorXd s = p1.h - p1.G * x;
  const int32_t first = p1.cones.nonneg - 2 * ne - 2;
  for (int32_t e = 0; e < ne; ++e) {
    const double xl = d.e0[e] / b->scale();
    CHECK(s[first + 2 * e] == doctest::Approx(0.25 * xl).epsilon(1e-12));
    CHECK(s[first + 2 * e + 1] == doctest::Approx(0.35 * xl).epsilon(1e-12));
  }
  CHECK(s[first + 2 * ne] == doctest::Approx(0.25).epsilon(1e-12));
  CHECK(s[first + 2 * ne + 1] == doctest::Approx(0.35).epsilon(1e-12));
  CHECK(p1.q[b->layout().d] == 1.0);
  Eigen::VectorXd e2 = d.e0;
  e2[0] *= 1.05;
  REQUIRE(b->linearize(e2));
  CHECK(b->problem().same_pattern(p1));
}

TEST_CASE("variants.min_change.optimum_matches_lp_duality") {
  OneVertex d;
  const double r = 0.01;
  auto b = variants::ProblemBuilder::create(
      d.input(r), {.variant = Variant::kV3, .min_change = true, .min_change_energy_weight = 0.0});
  REQUIRE(b);
  auto res = testing::solve_at(*b, d.e0);
  REQUIRE(res);
  REQUIRE(res->status == ipm::Status::kSolved);
  const double expect = r / d.a_norm1();
  CHECK(res->x[b->layout().d] == doctest::Approx(expect).epsilon(1e-5));
  CHECK(res->x[b->layout().u] == doctest::Approx(0.0).epsilon(1e-8));
  const Eigen::VectorXd e = b->edge_lengths(res->x);
  CHECK(b->model_error(e) < 1e-7);  // the linearized curvature is met
  const double sc = res->x[b->layout().s];
  CHECK(std::abs(sc - 1.0) <= expect * (1 + 1e-5));
  CHECK(((e - sc * d.e0).cwiseQuotient(d.e0)).cwiseAbs().maxCoeff() <= expect * (1 + 1e-5));
  // With the energy tie-break the change grows only slightly (weight 1e-2 per E/E_l).
  auto bw =
      variants::ProblemBuilder::create(d.input(r), {.variant = Variant::kV3, .min_change = true});
  REQUIRE(bw);
  REQUIRE(bw->linearize(d.e0));
  ipm::Solver solver2(ipm::Settings{});
  auto rw = solver2.solve(bw->problem());
  REQUIRE(rw);
  CHECK(rw->x[bw->layout().d] == doctest::Approx(expect).epsilon(1e-2));
  CHECK(bw->model_error(bw->edge_lengths(rw->x)) < 1e-7);
}
