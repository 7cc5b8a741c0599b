// Tests for flatten/: the step against a dense pseudo-inverse of a finite-difference Jacobian
// of K in log e (independent of curvature::CurvatureJacobian), quadratic convergence to
// 1e-10 on closed meshes whose every vertex is constrained (the Gauss–Bonnet null vector) and
// on a disk with a free boundary, no change of the global scale, the admissible callback, and
// the error paths.
#include "flatten/least_change.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "curvature/curvature.h"
#include "curvature/metric_fixture.h"
#include "curvature/test_meshes.h"
#include "mesh/topology.h"

namespace bdflat::flatten {
namespace {

using Fixture = testmesh::MetricFixture;

Fixture make(const mesh::Mesh& m) { return testmesh::with_metric(m); }

// e ∘ exp(noise), noise uniform in [−amp, amp], deterministic.
Eigen::VectorXd perturbed(const Eigen::VectorXd& e, double amp, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amp, amp);
  Eigen::VectorXd out = e;
  for (Eigen::Index i = 0; i < e.size(); ++i) out[i] *= std::exp(d(rng));
  return out;
}

// Interior vertices constrained (1), boundary ones free (0).
std::vector<uint8_t> interior(const mesh::Topology& topo) {
  std::vector<uint8_t> c(static_cast<size_t>(topo.num_vertices), 1);
  const Eigen::VectorXd flat = curvature::flat_angle_sums(topo);
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (std::abs(flat[v] - std::acos(-1.0)) < 1e-12) c[static_cast<size_t>(v)] = 0;
  }
  return c;
}

double max_error(const Fixture& f,
                 const Eigen::VectorXd& e,
                 const Eigen::VectorXd& target,
                 const std::vector<uint8_t>& c) {
  const Eigen::VectorXd K = curvature::gaussian_curvature(f.topo, e);
  double err = 0.0;
  for (mesh::Index v = 0; v < f.topo.num_vertices; ++v) {
    if (c[static_cast<size_t>(v)]) err = std::max(err, std::abs(K[v] - target[v]));
  }
  return err;
}

TEST_CASE("flatten.direction_is_the_minimum_norm_solution_of_the_linearized_equations") {
  // Ĵ = ∂K/∂log e by central differences of gaussian_curvature, rows of the constrained
  // vertices; δ_ref = pinv(Ĵ) r (complete orthogonal decomposition): the minimum-norm solution.
  for (const bool closed : {true, false}) {
    CAPTURE(closed);
    const Fixture f = make(closed ? testmesh::torus(6, 5) : testmesh::grid_disk(4));
    const std::vector<uint8_t> c =
        closed ? std::vector<uint8_t>(static_cast<size_t>(f.topo.num_vertices), 1)
               : interior(f.topo);
    const Eigen::VectorXd e = perturbed(f.e0, 0.05, 7);
    const Eigen::VectorXd target = curvature::gaussian_curvature(f.topo, perturbed(f.e0, 0.05, 8));
    std::vector<mesh::Index> rows;
    for (mesh::Index v = 0; v < f.topo.num_vertices; ++v) {
      if (c[static_cast<size_t>(v)]) rows.push_back(v);
    }
    const auto m = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd jhat(m, f.topo.num_edges);
    constexpr double kH = 1e-6;
    for (Eigen::Index k = 0; k < f.topo.num_edges; ++k) {
      Eigen::VectorXd ep = e, em = e;
      ep[k] *= std::exp(kH);
      em[k] *= std::exp(-kH);
      const Eigen::VectorXd d =
          (curvature::gaussian_curvature(f.topo, ep) - curvature::gaussian_curvature(f.topo, em)) /
          (2 * kH);
      for (Eigen::Index i = 0; i < m; ++i) jhat(i, k) = d[rows[static_cast<size_t>(i)]];
    }
    const Eigen::VectorXd K = curvature::gaussian_curvature(f.topo, e);
    Eigen::VectorXd r(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      r[i] = target[rows[static_cast<size_t>(i)]] - K[rows[static_cast<size_t>(i)]];
    }
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
    cod.setThreshold(1e-7);  // FD noise ~1e-10; the Gauss–Bonnet singular value is ~1e-16
    cod.compute(jhat);
    const Eigen::VectorXd ref = cod.solve(r);
    auto delta = least_change_direction(f.topo, e, target, c);
    REQUIRE(delta.has_value());
    CHECK(cod.rank() == (closed ? m - 1 : m));  // Gauss–Bonnet: one null vector when closed
    CHECK((*delta - ref).norm() <= 1e-5 * ref.norm());
    CHECK(std::abs(delta->sum()) <= 1e-9 * delta->lpNorm<1>());  // no uniform scale (Ĵ 1 = 0)
    CHECK(ref.norm() > 1e-3);                                    // the test is not vacuous
  }
}

TEST_CASE("flatten.converges_quadratically_to_a_reachable_target") {
  // Closed (every vertex constrained: Ĵ Ĵᵀ singular along 1) and a disk with a free boundary.
  for (const int which : {0, 1, 2}) {
    CAPTURE(which);
    const Fixture f = make(which == 0   ? testmesh::torus(12, 9)
                           : which == 1 ? testmesh::voxel_genus(2)
                                        : testmesh::grid_disk(8));
    const std::vector<uint8_t> c =
        which < 2 ? std::vector<uint8_t>(static_cast<size_t>(f.topo.num_vertices), 1)
                  : interior(f.topo);
    const Eigen::VectorXd solution = perturbed(f.e0, 0.02, 11);
    const Eigen::VectorXd target = curvature::gaussian_curvature(f.topo, solution);
    const Eigen::VectorXd start = perturbed(solution, 0.01, 12);
    auto res = least_change_flatten(f.topo, start, target, c);
    REQUIRE(res.has_value());
    CHECK(res->status == Status::kFlat);
    CHECK(res->error <= 1e-10);
    CHECK(max_error(f, res->e, target, c) == doctest::Approx(res->error).epsilon(1e-6));
    CHECK(curvature::check_metric(f.topo, res->e));
    REQUIRE(res->errors.size() >= 3);
    CHECK(res->errors.front() > 1e-3);
    CHECK(res->iterations <= 6);
    // Quadratic: once the error is small, each step squares it (up to a constant).
    for (size_t k = 1; k + 1 < res->errors.size(); ++k) {
      if (res->errors[k] < 1e-3 && res->errors[k + 1] > 1e-10) {
        CHECK(res->errors[k + 1] <= 100.0 * res->errors[k] * res->errors[k]);
      }
    }
    // The least change: a small relative change of the start, well below the distance of an
    // unrelated flat metric (the perturbation that made the start, 1%).
    CHECK(res->max_log_change < 0.05);
    CHECK(res->max_log_change > 0.0);
  }
}

// Settings::polish_to_floor: once below tol_abs the steps go on while each halves the error;
// it ends far below the error where the plain rule stops, after more steps, every step but
// the last having halved the error; from a flat start it polishes too.
TEST_CASE("flatten.polish_to_the_rounding_floor") {
  const Fixture f = make(testmesh::torus(12, 9));
  const std::vector<uint8_t> c(static_cast<size_t>(f.topo.num_vertices), 1);
  const Eigen::VectorXd solution = perturbed(f.e0, 0.02, 21);
  const Eigen::VectorXd target = curvature::gaussian_curvature(f.topo, solution);
  const Eigen::VectorXd start = perturbed(solution, 0.01, 22);
  Settings plain;
  plain.tol_abs = 1e-6;  // so that the plain rule stops well above the floor
  Settings loose = plain;
  loose.polish_to_floor = true;
  auto a = least_change_flatten(f.topo, start, target, c, plain);
  auto b = least_change_flatten(f.topo, start, target, c, loose);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == Status::kFlat);
  CHECK(b->status == Status::kFlat);
  CHECK(a->error > 1e-12);
  CHECK(b->error < 1e-13);
  CHECK(b->iterations > a->iterations);
  CHECK(max_error(f, b->e, target, c) == doctest::Approx(b->error).epsilon(1e-6));
  const auto& err = b->errors;
  REQUIRE(err.size() >= 3);
  for (size_t k = 1; k + 1 < err.size(); ++k) CHECK(err[k] <= 0.5 * err[k - 1]);
  // From a flat start (the plain result) the polish also goes on to the floor.
  auto c2 = least_change_flatten(f.topo, a->e, target, c, loose);
  REQUIRE(c2);
  CHECK(c2->status == Status::kFlat);
  CHECK(c2->error < 1e-13);
  CHECK(c2->iterations >= 1);
}

TEST_CASE("flatten.admissible_rejects_every_trial") {
  const Fixture f = make(testmesh::torus(8, 6));
  const std::vector<uint8_t> c(static_cast<size_t>(f.topo.num_vertices), 1);
  const Eigen::VectorXd target = curvature::gaussian_curvature(f.topo, perturbed(f.e0, 0.02, 3));
  Settings s;
  s.max_halvings = 4;
  auto res = least_change_flatten(f.topo, f.e0, target, c, s,
                                  [](const Eigen::VectorXd&) { return false; });
  REQUIRE(res.has_value());
  CHECK(res->status == Status::kNoDescent);
  CHECK(res->iterations == 0);
  CHECK(res->e == f.e0);
  CHECK(res->error == doctest::Approx(max_error(f, f.e0, target, c)));
  CHECK(res->message.find("no step") != std::string::npos);
}

TEST_CASE("flatten.already_flat_and_nothing_constrained") {
  const Fixture f = make(testmesh::grid_disk(3));
  const Eigen::VectorXd K = curvature::gaussian_curvature(f.topo, f.e0);
  auto flat = least_change_flatten(f.topo, f.e0, K, interior(f.topo));
  REQUIRE(flat.has_value());
  CHECK(flat->status == Status::kFlat);
  CHECK(flat->iterations == 0);
  const std::vector<uint8_t> none(static_cast<size_t>(f.topo.num_vertices), 0);
  auto free = least_change_flatten(f.topo, f.e0, Eigen::VectorXd::Zero(f.topo.num_vertices), none);
  REQUIRE(free.has_value());
  CHECK(free->status == Status::kFlat);
  CHECK(free->error == 0.0);
}

TEST_CASE("flatten.errors_and_settings") {
  const Fixture f = make(testmesh::octahedron());
  const std::vector<uint8_t> c(static_cast<size_t>(f.topo.num_vertices), 1);
  const Eigen::VectorXd K = curvature::gaussian_curvature(f.topo, f.e0);
  CHECK_FALSE(least_change_flatten(f.topo, f.e0.head(3), K, c).has_value());
  CHECK_FALSE(least_change_flatten(f.topo, f.e0, K.head(2), c).has_value());
  CHECK_FALSE(least_change_flatten(f.topo, f.e0, K, std::vector<uint8_t>(2, 1)).has_value());
  Eigen::VectorXd broken = f.e0;
  broken[0] = 100.0 * f.e0.maxCoeff();  // breaks a triangle inequality
  auto bad = least_change_flatten(f.topo, broken, K, c);
  REQUIRE_FALSE(bad.has_value());
  CHECK(bad.error().message.find("not a valid metric") != std::string::npos);
  Settings s;
  CHECK(s.validate());
  s.max_ratio = 1.0;
  CHECK_FALSE(s.validate());
  s = Settings{};
  s.tol_abs = 0.0;
  CHECK_FALSE(s.validate());
  s = Settings{};
  s.max_halvings = -1;
  CHECK_FALSE(s.validate());
  CHECK(std::string(to_string(Status::kSlow)) == "slow");
  CHECK(std::string(to_string(Status::kFactorization)) == "factorization_failed");
}

}  // namespace
}  // namespace bdflat::flatten
