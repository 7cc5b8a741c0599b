// The proximal term of the SCP subproblem (BuilderSettings::proximal_weight):
//   ½ρ Σ_e ((x_e − x_l,e)/max(x_l,e, kProximalFloor))²,  ρ = proximal_weight·E(e_l).
// Checked against an independent evaluation of that sum at arbitrary points (the objective
// ½xᵀPx + qᵀx + c with and without the term), and by its optimum: with the hard curvature row
// of one vertex and a weight that dominates the energy, the relative change y minimizes ‖y‖₂
// subject to a·y = r, so y is parallel to a (a_e = e_e·∂K_v/∂e_e by central finite differences
// of curvature::gaussian_curvature, not the builder's Jacobian).
#include <doctest/doctest.h>

#include <cmath>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

double objective(const ipm::Problem& p, const Eigen::VectorXd& x) {
  const Eigen::VectorXd px = p.P.selfadjointView<Eigen::Upper>() * x;
  return 0.5 * x.dot(px) + p.q.dot(x) + p.objective_offset;
}

// Linearizes both builders at e_l and compares the objectives' difference at a few points
// with the proximal sum evaluated directly (weight 0.25).
void check_term(variants::ProblemBuilder& plain,
                variants::ProblemBuilder& prox,
                const Eigen::VectorXd& e_l) {
  auto lp = plain.linearize(e_l);
  auto lx = prox.linearize(e_l);
  REQUIRE(lp);
  REQUIRE(lx);
  CHECK(lx->lambda == lp->lambda);
  const double rho = 0.25 * lx->energy;
  const Eigen::VectorXd x_l = e_l / prox.scale();
  for (double c : {1.0, 1.1, 0.7}) {
    Eigen::VectorXd x = prox.point_at(c * e_l);
    for (Eigen::Index k = 0; k < x_l.size(); k += 2) x[k] *= 1.0 + 0.01 * double(k % 7);
    double expect = 0.0;
    for (Eigen::Index k = 0; k < x_l.size(); ++k) {
      const double y = (x[k] - x_l[k]) / std::max(x_l[k], variants::kProximalFloor);
      expect += 0.5 * rho * y * y;
    }
    CHECK(objective(prox.problem(), x) - objective(plain.problem(), x) ==
          doctest::Approx(expect).epsilon(1e-10));
  }
}

}  // namespace

TEST_CASE("variants.proximal.objective_term") {
  testing::BumpyDisk d(0.4);
  REQUIRE(!variants::BuilderSettings{.proximal_weight = -1.0}.validate());
  REQUIRE(!variants::BuilderSettings{.proximal_weight = NAN}.validate());
  Eigen::VectorXd e_l = d.e0;
  for (Eigen::Index k = 0; k < e_l.size(); k += 3) e_l[k] *= 1.02;
  for (Variant v : {Variant::kV1, Variant::kV3}) {
    CAPTURE(variants::to_string(v));
    const auto in = testing::builder_input(d.topo, d.e0, v, {}, {1.0, 0.0, 0.0});
    auto plain = variants::ProblemBuilder::create(in, {.variant = v});
    auto prox = variants::ProblemBuilder::create(in, {.variant = v, .proximal_weight = 0.25});
    REQUIRE(plain);
    REQUIRE(prox);
    // e_l near e0 (x_l ~ 1), and 1e-3·e_l (every x_l below kProximalFloor: the floor branch).
    check_term(*plain, *prox, e_l);
    check_term(*plain, *prox, 1e-3 * e_l);
    const ipm::Problem first = prox->problem();
    REQUIRE(prox->linearize(d.e0));
    CHECK(prox->problem().same_pattern(first));
    // At x = x_l the term is zero.
    const Eigen::VectorXd at_l = prox->point_at(d.e0);
    REQUIRE(plain->linearize(d.e0));
    CHECK(objective(prox->problem(), at_l) ==
          doctest::Approx(objective(plain->problem(), at_l)).epsilon(1e-12));
  }
}

TEST_CASE("variants.proximal.dominant_weight_gives_the_minimum_norm_change") {
  testing::BumpyDisk d(0.4);
  constexpr mesh::Index kV = 12;  // the centre of the 5 x 5 grid
  const double r = 0.01;
  // V1: E(e0) = max τ = 1, so ρ = the weight (V3's E(e0) = 0 would switch the term off).
  const auto in = testing::one_vertex_input(d.topo, d.e0, kV, r, Variant::kV1);
  auto b = variants::ProblemBuilder::create(
      in, {.variant = Variant::kV1, .hard_curvature = true, .proximal_weight = 1e4});
  REQUIRE(b);
  auto res = testing::solve_at(*b, d.e0);
  REQUIRE(res);
  REQUIRE(res->status == ipm::Status::kSolved);
  const Eigen::VectorXd y = (b->edge_lengths(res->x) - d.e0).cwiseQuotient(d.e0);
  const Eigen::VectorXd a = testing::log_curvature_gradient(d.topo, d.e0, kV);
  CHECK(a.dot(y) == doctest::Approx(r).epsilon(1e-4));  // the linearized row holds
  CHECK(a.dot(y) / (a.norm() * y.norm()) > 0.999);      // y ∥ a: the minimum-norm change
  CHECK(y.norm() == doctest::Approx(r / a.norm()).epsilon(2e-3));
}

// set_edge_proximal_scale (the SCP loop's local damping): the term becomes
// ½ρ Σ_e c_e ((x_e − x_l,e)/m_e)², checked like the plain term above; bad scales are refused
// and leave the builder as it was.
TEST_CASE("variants.proximal.per_edge_scale") {
  testing::BumpyDisk d(0.4);
  const auto in = testing::builder_input(d.topo, d.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  auto plain = variants::ProblemBuilder::create(in, {.variant = Variant::kV1});
  auto prox =
      variants::ProblemBuilder::create(in, {.variant = Variant::kV1, .proximal_weight = 0.25});
  REQUIRE(plain);
  REQUIRE(prox);
  const Eigen::Index n = d.e0.size();
  CHECK(!prox->set_edge_proximal_scale(Eigen::VectorXd::Ones(n - 1)));
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(n);
  bad[3] = 0.5;
  CHECK(!prox->set_edge_proximal_scale(bad));
  bad[3] = NAN;
  CHECK(!prox->set_edge_proximal_scale(bad));
  Eigen::VectorXd c(n);
  for (Eigen::Index k = 0; k < n; ++k) c[k] = 1.0 + double(k % 5) * 7.5;
  REQUIRE(prox->set_edge_proximal_scale(c));
  Eigen::VectorXd e_l = d.e0;
  for (Eigen::Index k = 0; k < n; k += 3) e_l[k] *= 1.02;
  auto lp = plain->linearize(e_l);
  auto lx = prox->linearize(e_l);
  REQUIRE(lp);
  REQUIRE(lx);
  const double rho = 0.25 * lx->energy;
  const Eigen::VectorXd x_l = e_l / prox->scale();
  Eigen::VectorXd x = prox->point_at(1.1 * e_l);
  for (Eigen::Index k = 0; k < n; k += 2) x[k] *= 1.0 + 0.01 * double(k % 7);
  double expect = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double y = (x[k] - x_l[k]) / std::max(x_l[k], variants::kProximalFloor);
    expect += 0.5 * c[k] * rho * y * y;
  }
  CHECK(objective(prox->problem(), x) - objective(plain->problem(), x) ==
        doctest::Approx(expect).epsilon(1e-10));
  // Back to all 1 (empty): the plain term again.
  REQUIRE(prox->set_edge_proximal_scale({}));
  check_term(*plain, *prox, e_l);
}
