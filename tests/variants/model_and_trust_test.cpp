// ProblemBuilder::model_error (the linear curvature model of [CLW16 §7.1, Eq. 13]) against
// the true curvature (curvature::gaussian_curvature), and the trust-region box rows
// e_l·exp(−δ) ≤ e ≤ e_l·exp(δ): values, fixed pattern, and an SOCP solution that obeys them.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

struct Disk : testing::BumpyDisk {
  Disk() : BumpyDisk(0.4) {}
  variants::BuilderInput input() const {
    return testing::builder_input(topo, e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  }
  Eigen::VectorXd direction(unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    Eigen::VectorXd v(e0.size());
    for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = e0[k] * d(rng);
    return v;
  }
  double true_error(const variants::ProblemBuilder& b, const Eigen::VectorXd& e) const {
    const Eigen::VectorXd K = curvature::gaussian_curvature(topo, e);
    double err = 0;
    for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
      if (b.input().constrained[static_cast<size_t>(v)]) {
        err = std::max(err, std::abs(K[v] - b.input().target_curvature[v]));
      }
    }
    return err;
  }
};

}  // namespace

TEST_CASE("variants.builder.model_error_is_first_order_accurate") {
  Disk d;
  auto b = variants::ProblemBuilder::create(d.input(), {});
  REQUIRE(b);
  CHECK(std::isnan(b->model_error(d.e0)));  // no linearization yet
  auto lin = b->linearize(d.e0);
  REQUIRE(lin);
  REQUIRE(lin->residual_inf > 1e-3);
  CHECK(b->model_error(d.e0) == doctest::Approx(lin->residual_inf).epsilon(1e-12));
  CHECK(b->model_error(2.5 * d.e0) == doctest::Approx(lin->residual_inf).epsilon(1e-9));  // J e = 0
  // |model − truth| = O(t²) along e0 + t·v: halving t divides the gap by ~4.
  const Eigen::VectorXd v = d.direction(11);
  double prev = 0;
  for (double t : {0.02, 0.01, 0.005}) {
    const Eigen::VectorXd e = d.e0 + t * v;
    const double gap = std::abs(b->model_error(e) - d.true_error(*b, e));
    if (prev > 0) CHECK(gap < 0.35 * prev);
    prev = gap;
  }
  CHECK(std::isnan(b->model_error(Eigen::VectorXd::Ones(3))));
}

TEST_CASE("variants.builder.trust_region_rows") {
  Disk d;
  auto plain = variants::ProblemBuilder::create(d.input(), {});
  auto b = variants::ProblemBuilder::create(d.input(), {.trust_region = true});
  REQUIRE(plain);
  REQUIRE(b);
  CHECK(!plain->has_trust_region());
  CHECK(!plain->set_trust_radius(0.1));
  REQUIRE(b->has_trust_region());
  const int32_t ne = d.topo.num_edges;
  CHECK(b->problem().cones.nonneg == plain->problem().cones.nonneg + 2 * ne);
  CHECK(!b->set_trust_radius(0.0));
  CHECK(!b->set_trust_radius(std::nan("")));
  const double delta = 0.05;
  REQUIRE(b->set_trust_radius(delta));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  Eigen::VectorXd el = d.e0;
  for (Eigen::Index k = 0; k < el.size(); ++k) el[k] *= 1.0 + u(rng);
  REQUIRE(b->linearize(el));
  const ipm::Problem p1 = b->problem();
  // Slack of the box rows at x(e_l): (exp(δ) − 1)·x_l and (1 − exp(−δ))·x_l.
  const Eigen::VectorXd s = p1.h - p1.G * b->point_at(el);
  const int32_t first = p1.cones.nonneg - 2 * ne;
  for (int32_t e = 0; e < ne; ++e) {
    const double xl = el[e] / b->scale();
    CHECK(s[first + 2 * e] == doctest::Approx((std::exp(delta) - 1) * xl).epsilon(1e-10));
    CHECK(s[first + 2 * e + 1] == doctest::Approx((1 - std::exp(-delta)) * xl).epsilon(1e-10));
  }
  REQUIRE(b->set_trust_radius(0.5));
  CHECK(b->problem().same_pattern(p1));
  // The SOCP solution with a small box stays in it; without the box it leaves it.
  REQUIRE(b->set_trust_radius(0.01));
  REQUIRE(plain->linearize(el));
  ipm::Solver solver(ipm::Settings{});
  auto boxed = solver.solve(b->problem());
  ipm::Solver solver2(ipm::Settings{});
  auto free_run = solver2.solve(plain->problem());
  REQUIRE(boxed);
  REQUIRE(free_run);
  auto max_log = [&](const Eigen::VectorXd& x, const variants::ProblemBuilder& pb) {
    const Eigen::VectorXd e = pb.edge_lengths(x);
    double m = 0;
    for (int32_t k = 0; k < ne; ++k) m = std::max(m, std::abs(std::log(e[k] / el[k])));
    return m;
  };
  CHECK(max_log(boxed->x, *b) <= 0.01 * (1 + 1e-5));
  CHECK(max_log(free_run->x, *plain) > 0.02);
}
