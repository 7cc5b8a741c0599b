// Tests for cetm/: the Lobachevsky function (known values, derivative), the energy's
// gradient and Hessian against finite differences, Newton convergence to 1e-12 on closed
// meshes with reachable random targets (Gauss–Bonnet by construction), a free-boundary
// disk, and the failure / error paths.
#include "cetm/cetm.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>

#include "curvature/curvature.h"
#include "curvature/metric_fixture.h"
#include "curvature/test_meshes.h"
#include "mesh/topology.h"

namespace bdflat::cetm {
namespace {

using mesh::Index;

using Fixture = testmesh::MetricFixture;

Fixture make(const mesh::Mesh& m) { return testmesh::with_metric(m); }

Eigen::VectorXd random_u(Index n, std::mt19937& rng, double amp) {
  std::uniform_real_distribution<double> d(-amp, amp);
  Eigen::VectorXd u(n);
  for (Index i = 0; i < n; ++i) u[i] = d(rng);
  return u;
}

TEST_CASE("cetm.lobachevsky") {
  const double pi = std::numbers::pi;
  const double catalan = 0.915965594177219015054603514932384110774;
  CHECK(std::abs(lobachevsky(pi / 4) - catalan / 2) < 1e-15);
  CHECK(std::abs(lobachevsky(pi / 2)) < 2e-16);
  CHECK(std::abs(lobachevsky(0.0)) == 0.0);
  // Л(π/6) = (3/2) Л(π/3) (multiplication formula Л(2x) = 2Л(x) + 2Л(x + π/2)).
  CHECK(std::abs(lobachevsky(pi / 6) - 1.5 * lobachevsky(pi / 3)) < 4e-16);
  CHECK(std::abs(lobachevsky(pi / 6) - 0.50747080320482) < 1e-13);
  // π-periodic and odd.
  CHECK(std::abs(lobachevsky(0.3 + pi) - lobachevsky(0.3)) < 1e-14);
  CHECK(std::abs(lobachevsky(-0.3) + lobachevsky(0.3)) < 1e-15);
  // Л'(x) = −log|2 sin x|.
  for (double x : {1e-3, 0.1, 0.5, 1.0, 1.5, 2.0, 2.9, 3.1}) {
    const double h = 1e-5 * std::min(x, pi - x);
    const double fd = (lobachevsky(x + h) - lobachevsky(x - h)) / (2 * h);
    CHECK(std::abs(fd + std::log(2 * std::sin(x))) < 1e-8);
  }
}

TEST_CASE("cetm.energy_gradient_hessian_fd") {
  const unsigned seed = 31u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  for (const mesh::Mesh& m :
       {testmesh::octahedron(), testmesh::grid_disk(4), testmesh::torus(6, 5)}) {
    const Fixture fx = make(m);
    const Index n = fx.topo.num_vertices;
    const Eigen::VectorXd u = random_u(n, rng, 0.2);
    const Eigen::VectorXd theta = (random_u(n, rng, 1.0).array() + 2 * std::numbers::pi).matrix();
    const Eigen::VectorXd g = energy_gradient(fx.topo, fx.e0, u, theta);
    const Eigen::MatrixXd H = Eigen::MatrixXd(energy_hessian(fx.topo, fx.e0, u));
    CHECK((H - H.transpose()).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((H * Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff() < 1e-12);  // constants in kernel
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues().minCoeff() > -1e-12);
    for (Index v = 0; v < n; ++v) {
      const double h = 1e-5;
      Eigen::VectorXd up = u, um = u;
      up[v] += h;
      um[v] -= h;
      const double fd =
          (energy(fx.topo, fx.e0, up, theta) - energy(fx.topo, fx.e0, um, theta)) / (2 * h);
      CHECK(std::abs(fd - g[v]) < 1e-7 * (1.0 + std::abs(g[v])));
      // Hessian column = d(gradient)/du_v.
      const Eigen::VectorXd dg = (energy_gradient(fx.topo, fx.e0, up, theta) -
                                  energy_gradient(fx.topo, fx.e0, um, theta)) /
                                 (2 * h);
      CHECK((dg - H.col(v)).cwiseAbs().maxCoeff() < 1e-7 * (1.0 + H.col(v).cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("cetm.converges_closed_random_targets") {
  const unsigned seed = 2024u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  // (mesh, amplitude of u*): the voxel surface has near-right-isosceles triangles, and
  // amplitude 0.3 there makes Newton's path run into triangle inequalities (reported as
  // kMaxIterations by design, see cetm.h), so it uses 0.1.
  const std::pair<mesh::Mesh, double> cases[] = {{testmesh::octahedron(), 0.3},
                                                 {testmesh::torus(12, 8), 0.3},
                                                 {testmesh::voxel_genus(2), 0.1},
                                                 {testmesh::voxel_genus(3), 0.1}};
  for (const auto& [m, amp] : cases) {
    const Fixture fx = make(m);
    const Index n = fx.topo.num_vertices;
    // Targets: the angle sums of a random conformal metric exp(u*_i + u*_j) e0, so they are
    // reachable and satisfy Gauss–Bonnet by construction.
    const Eigen::VectorXd u_star = random_u(n, rng, amp);
    const Eigen::VectorXd theta =
        curvature::angle_sums(fx.topo, scaled_metric(fx.topo, fx.e0, u_star));
    auto res = solve(fx.topo, fx.e0, theta);
    REQUIRE(res.has_value());
    const Summary& s = res.value();
    CAPTURE(s.message);
    CHECK(s.status == Status::kConverged);
    CHECK(s.max_angle_error <= 1e-12);
    CHECK(s.iterations <= 12);
    const Eigen::VectorXd err = curvature::angle_sums(fx.topo, s.e) - theta;
    CHECK(err.cwiseAbs().maxCoeff() <= 1e-12);
    // Unique up to the gauge: u − u* is constant on the (connected) mesh.
    const Eigen::VectorXd d = s.u - u_star;
    CHECK(d.maxCoeff() - d.minCoeff() < 1e-9);
    // History starts at iteration 0 and the error decreases to tol.
    REQUIRE(s.history.size() == static_cast<size_t>(s.iterations) + 1);
    CHECK(s.history.front().iteration == 0);
    CHECK(s.history.back().max_angle_error <= 1e-12);
    for (size_t i = 1; i < s.history.size(); ++i)
      CHECK(s.history[i].energy <= s.history[i - 1].energy + 1e-9);
  }
}

// Settings::should_stop is asked before every Newton step: stopping after k steps returns the
// iterate of step k (the same as max_iterations = k would, but kStopped).
TEST_CASE("cetm.should_stop_ends_the_solve_where_it_is") {
  std::mt19937 rng(7u);
  const Fixture fx = make(testmesh::torus(12, 8));
  const Eigen::VectorXd theta = curvature::angle_sums(
      fx.topo, scaled_metric(fx.topo, fx.e0, random_u(fx.topo.num_vertices, rng, 0.3)));
  for (int k : {0, 2}) {
    CAPTURE(k);
    int asked = 0;
    Settings st;
    st.should_stop = [&asked, k] { return asked++ >= k; };
    auto stopped = solve(fx.topo, fx.e0, theta, st);
    REQUIRE(stopped);
    CHECK(stopped->status == Status::kStopped);
    CHECK(std::string(to_string(stopped->status)) == "stopped");
    CHECK(stopped->iterations == k);
    CHECK(asked == k + 1);
    Settings cap;
    cap.max_iterations = k;
    auto capped = solve(fx.topo, fx.e0, theta, cap);
    REQUIRE(capped);
    CHECK(capped->status == Status::kMaxIterations);
    CHECK(stopped->e == capped->e);
    CHECK(stopped->max_angle_error > 1e-6);  // not converged yet
  }
}

// Settings::tol_angle_floor: with tol_angle_abs below what doubles resolve, only the floor
// rule can end the solve; it fires once Newton stops gaining, below the floor. Without it
// the solve runs on to max_iterations (or a failed line search) and gains nothing.
TEST_CASE("cetm.stops_at_the_rounding_floor") {
  std::mt19937 rng(11u);
  const Fixture fx = make(testmesh::torus(24, 16));
  const Eigen::VectorXd theta = curvature::angle_sums(
      fx.topo, scaled_metric(fx.topo, fx.e0, random_u(fx.topo.num_vertices, rng, 0.05)));
  Settings st;
  st.tol_angle_abs = 1e-300;
  st.max_iterations = 40;
  auto floor = solve(fx.topo, fx.e0, theta, st);
  REQUIRE(floor);
  CAPTURE(floor->message);
  CHECK(floor->status == Status::kConverged);
  CHECK(floor->max_angle_error <= st.tol_angle_floor);
  CHECK(floor->iterations < 15);
  CHECK(floor->message.find("tol_angle_floor") != std::string::npos);
  const auto& h = floor->history;
  REQUIRE(h.size() >= 2);
  const bool not_halved = h.back().max_angle_error > 0.5 * h[h.size() - 2].max_angle_error;
  CHECK((not_halved || floor->message.find("no step lowers it") != std::string::npos));
  // The step before the last one halved the error: the rule waits for Newton to stall.
  if (h.size() >= 3)
    CHECK(h[h.size() - 2].max_angle_error <= 0.5 * h[h.size() - 3].max_angle_error);
  Settings off = st;
  off.tol_angle_floor = 0.0;
  auto on = solve(fx.topo, fx.e0, theta, off);
  REQUIRE(on);
  CHECK(on->status != Status::kConverged);
  CHECK(on->iterations > floor->iterations);
  CHECK(on->max_angle_error >= 0.1 * floor->max_angle_error);
  Settings bad = st;
  bad.tol_angle_floor = -1.0;
  CHECK_FALSE(bad.validate().has_value());
}

TEST_CASE("cetm.two_components_and_unreferenced_vertex") {
  // An octahedron (fully targeted: gauge pin) + a disk (boundary free) + an unreferenced
  // vertex, in one mesh.
  mesh::Mesh m = testmesh::octahedron();
  const mesh::Mesh d = testmesh::grid_disk(5);
  const Index off = m.num_vertices();
  for (const auto& p : d.positions) m.positions.push_back({p[0] + 5, p[1], p[2]});
  for (const auto& f : d.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  m.positions.push_back({9, 9, 9});
  const Fixture fx = make(m);
  REQUIRE(fx.topo.num_components == 2);
  std::mt19937 rng(8u);
  Eigen::VectorXd u_star = random_u(fx.topo.num_vertices, rng, 0.2);
  for (Index v = off; v < fx.topo.num_vertices; ++v) {
    if (fx.topo.vertex_on_boundary[static_cast<size_t>(v)] ||
        !fx.topo.vertex_referenced[static_cast<size_t>(v)])
      u_star[v] = 0.0;
  }
  Eigen::VectorXd theta = curvature::angle_sums(fx.topo, scaled_metric(fx.topo, fx.e0, u_star));
  for (Index v = off; v < fx.topo.num_vertices; ++v) {
    if (fx.topo.vertex_on_boundary[static_cast<size_t>(v)] ||
        !fx.topo.vertex_referenced[static_cast<size_t>(v)])
      theta[v] = NAN;
  }
  auto res = solve(fx.topo, fx.e0, theta);
  REQUIRE(res.has_value());
  CAPTURE(res->message);
  CHECK(res->status == Status::kConverged);
  // Octahedron: u − u* constant (gauge); disk: u = u* exactly (Dirichlet u = 0 on the boundary).
  const Eigen::VectorXd du = res->u - u_star;
  CHECK(du.head(off).maxCoeff() - du.head(off).minCoeff() < 1e-9);
  CHECK(du.tail(fx.topo.num_vertices - off).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(res->u[fx.topo.num_vertices - 1] == 0.0);
}

TEST_CASE("cetm.gauss_bonnet_residual_goes_to_the_pin") {
  // Targets off Gauss–Bonnet by 1e-9 (as from a cone file with rounded angles): the
  // non-pinned vertices converge to 1e-12, the pin (vertex 0) keeps the residual.
  const Fixture fx = make(testmesh::octahedron());
  std::mt19937 rng(12u);
  const Eigen::VectorXd u_star = random_u(fx.topo.num_vertices, rng, 0.2);
  Eigen::VectorXd theta = curvature::angle_sums(fx.topo, scaled_metric(fx.topo, fx.e0, u_star));
  theta[3] += 1e-9;
  auto res = solve(fx.topo, fx.e0, theta);
  REQUIRE(res.has_value());
  CAPTURE(res->message);
  CHECK(res->status == Status::kConverged);
  CHECK(res->gauss_bonnet_residual == doctest::Approx(1e-9).epsilon(1e-3));
  const Eigen::VectorXd err = curvature::angle_sums(fx.topo, res->e) - theta;
  CHECK(std::abs(std::abs(err[0]) - 1e-9) < 1e-12);
  CHECK(err.tail(5).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(res->message.find("Gauss-Bonnet residual") != std::string::npos);
}

TEST_CASE("cetm.flat_torus_and_free_boundary_disk") {
  {
    const Fixture fx = make(testmesh::torus(16, 10));
    const Eigen::VectorXd theta =
        Eigen::VectorXd::Constant(fx.topo.num_vertices, 2 * std::numbers::pi);
    auto res = solve(fx.topo, fx.e0, theta);
    REQUIRE(res.has_value());
    CHECK(res->status == Status::kConverged);
    CHECK(curvature::gaussian_curvature(fx.topo, res->e).cwiseAbs().maxCoeff() <= 1e-12);
    // The finisher use [CLW16 §8.2]: start from a non-conformal metric (every edge scaled
    // independently by up to 2%), flatten it completely.
    std::mt19937 rng(5u);
    std::uniform_real_distribution<double> d(0.98, 1.02);
    Eigen::VectorXd e1 = fx.e0;
    for (Index i = 0; i < e1.size(); ++i) e1[i] *= d(rng);
    auto res1 = solve(fx.topo, e1, theta);
    REQUIRE(res1.has_value());
    CAPTURE(res1->message);
    CHECK(res1->status == Status::kConverged);
    CHECK(res1->iterations <= 10);
    CHECK(curvature::gaussian_curvature(fx.topo, res1->e).cwiseAbs().maxCoeff() <= 1e-12);
  }
  {
    // Interior vertices flat, boundary free (NaN): u = 0 on the boundary.
    const Fixture fx = make(testmesh::grid_disk(8));
    Eigen::VectorXd theta(fx.topo.num_vertices);
    for (Index v = 0; v < fx.topo.num_vertices; ++v) {
      theta[v] = fx.topo.vertex_on_boundary[static_cast<size_t>(v)] ? NAN : 2 * std::numbers::pi;
    }
    auto res = solve(fx.topo, fx.e0, theta);
    REQUIRE(res.has_value());
    CHECK(res->status == Status::kConverged);
    const Eigen::VectorXd K = curvature::gaussian_curvature(fx.topo, res->e);
    for (Index v = 0; v < fx.topo.num_vertices; ++v) {
      if (fx.topo.vertex_on_boundary[static_cast<size_t>(v)]) {
        CHECK(res->u[v] == 0.0);
      } else {
        CHECK(std::abs(K[v]) <= 1e-12);
      }
    }
    CHECK(std::abs(K.sum() - 2 * std::numbers::pi) < 1e-10);
  }
}

TEST_CASE("cetm.failures_and_errors") {
  const Fixture fx = make(testmesh::tetrahedron());
  const double pi = std::numbers::pi;
  // Unreachable: vertex 0 has 3 corners (< 3π in total), target 3.2π; the others share the
  // rest of Gauss–Bonnet, Σ(2π − Θ) = 4π.
  Eigen::VectorXd theta(4);
  theta[0] = 3.2 * pi;
  theta[1] = theta[2] = theta[3] = 2 * pi - (4 * pi - (2 * pi - theta[0])) / 3;
  Settings capped;
  capped.max_iterations = 30;
  auto res = solve(fx.topo, fx.e0, theta, capped);
  REQUIRE(res.has_value());
  CAPTURE(res->message);
  CHECK(res->status == Status::kTriangleInequality);
  CHECK(res->max_angle_error > 0.1);
  CHECK(curvature::check_metric(fx.topo, res->e).has_value());  // the returned metric is valid
  CHECK_FALSE(res->message.empty());

  // Gauss–Bonnet violated → error, not a status.
  Eigen::VectorXd bad = Eigen::VectorXd::Constant(4, pi);
  bad[0] = 1.0;
  auto err = solve(fx.topo, fx.e0, bad);
  REQUIRE_FALSE(err.has_value());
  CHECK(err.error().code == ErrorCode::kInvalidCones);
  CHECK_FALSE(solve(fx.topo, fx.e0, Eigen::VectorXd::Zero(3)).has_value());
  Settings bad_tol;
  bad_tol.tol_angle_abs = 0;
  CHECK_FALSE(bad_tol.validate().has_value());
  Settings bad_shrink;
  bad_shrink.step_shrink = 1.5;
  CHECK_FALSE(bad_shrink.validate().has_value());
  CHECK(Settings{}.validate().has_value());
  CHECK(std::string(to_string(Status::kTriangleInequality)) == "triangle inequality");
}

}  // namespace
}  // namespace bdflat::cetm
