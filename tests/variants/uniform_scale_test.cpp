// ProblemBuilder::best_uniform_scale against a scan of E(c·e) over log c, and
// set_step_weights' effect on λ_l at a flat metric (scp's flat descent uses both).
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

// e0 with every squared length scaled by c·(1 ± amp): a distorted metric at a wrong scale.
Eigen::VectorXd scaled_noisy(const Eigen::VectorXd& e0, double c, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amp, amp);
  Eigen::VectorXd e = c * e0;
  for (Eigen::Index k = 0; k < e.size(); ++k) e[k] *= 1.0 + d(rng);
  return e;
}

}  // namespace

TEST_CASE("variants.best_uniform_scale_matches_a_scan") {
  const testing::BumpyDisk disk(0.3);
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV4}) {
    CAPTURE(variants::to_string(v));
    auto b = variants::ProblemBuilder::create(
        testing::builder_input(disk.topo, disk.e0, v, {}, {1.0, 0.0, 0.0}), {.variant = v});
    REQUIRE(b);
    const Eigen::VectorXd e = scaled_noisy(disk.e0, 7.0, 0.1, 3);
    REQUIRE(curvature::check_metric(disk.topo, e));
    const double c = b->best_uniform_scale(e);
    const auto [lo, hi] = b->feasible_scale_range(e);
    CHECK(c >= lo * (1 - 1e-12));
    CHECK(c <= hi * (1 + 1e-12));
    // A scan of 4001 scales over [1e-3, 1e3] inside the range: none beats c by more than the
    // scan's own resolution allows.
    double best = std::numeric_limits<double>::infinity(), best_c = 1.0;
    for (int i = 0; i <= 4000; ++i) {
      const double ci = std::exp(std::log(1e-3) + i * (std::log(1e6) / 4000.0));
      if (ci < lo || ci > hi) continue;
      const double E = b->energy(ci * e);
      if (E < best) {
        best = E;
        best_c = ci;
      }
    }
    CHECK(b->energy(c * e) <= best * (1 + 1e-9));
    CHECK(std::abs(std::log(c / best_c)) < 0.01);
    CHECK(b->energy(c * e) < b->energy(e));  // e was at the wrong scale
  }
}

TEST_CASE("variants.set_step_weights_sets_the_residual_floor_of_lambda") {
  const testing::BumpyDisk disk(0.3);
  auto b = variants::ProblemBuilder::create(
      testing::builder_input(disk.topo, disk.e0, Variant::kV1, {}, {1.0, 0.0, 0.0}),
      {.variant = Variant::kV1, .proximal_weight = 3e-4});
  REQUIRE(b);
  // A flat metric of the disk: every interior vertex flat. The flat disk's own lengths:
  // planar positions (z = 0) of the same mesh.
  mesh::Mesh flat = disk.mesh;
  for (auto& p : flat.positions) p[2] = 0.0;
  const Eigen::VectorXd ef = testing::squared_lengths(disk.topo, flat);
  auto lin = b->linearize(ef);
  REQUIRE(lin);
  CHECK(lin->residual_inf < 1e-9);
  CHECK(lin->lambda > 1e9);  // 100·E/max(‖r‖∞, 1e-14)
  REQUIRE(b->set_step_weights(3e-5, 1e-3));
  lin = b->linearize(ef);
  REQUIRE(lin);
  CHECK(lin->lambda == doctest::Approx(100.0 * std::max(lin->energy, 1.0) / 1e-3).epsilon(1e-12));
  CHECK(b->settings().proximal_weight == 3e-5);
  CHECK_FALSE(b->set_step_weights(3e-5, 0.0));  // the floor must be > 0
  CHECK_FALSE(b->set_step_weights(-1.0, 1e-3));
  CHECK(b->settings().lambda_residual_floor == 1e-3);  // unchanged by the refused calls
}
