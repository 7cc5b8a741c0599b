// Cone placement: the Poisson solve against independent computations (the residual of
// L u = b, a dense solve of the Dirichlet system, capacitance updates vs refactoring), and
// the greedy's contracts: exact Gauss-Bonnet on closed meshes, quantized angles, max_cones,
// no cones on the boundary or next to each other.
#include "cone_placement/cone_placement.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "cetm/cetm.h"
#include "cone_placement/cone_angles.h"
#include "cone_placement/scale_factor_solver.h"
#include "curvature/curvature.h"
#include "io/cones.h"
#include "io/read_mesh.h"
#include "mesh/topology.h"

namespace cp = bdflat::cone_placement;
using bdflat::mesh::Index;

namespace {

const std::string kData = BDFLAT_TEST_DATA_DIR;

struct Fixture {
  bdflat::io::LoadedMesh m;
  Eigen::VectorXd e0;
};

Fixture load(const std::string& name) {
  auto m = bdflat::io::load_mesh(kData + "/" + name);
  REQUIRE(m);
  auto e0 = bdflat::curvature::squared_lengths_from_positions(m->topology, m->mesh.positions);
  REQUIRE(e0);
  return {std::move(*m), std::move(*e0)};
}

std::vector<double> flat_targets(const bdflat::mesh::Topology& topo) {
  std::vector<double> t(static_cast<size_t>(topo.num_vertices), 2 * M_PI);
  for (size_t v = 0; v < t.size(); ++v) {
    if (topo.vertex_on_boundary[v] != 0) t[v] = NAN;
  }
  return t;
}

Eigen::VectorXd areas(const Fixture& f) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(f.m.topology.num_vertices);
  for (Index k = 0; k < f.m.topology.num_faces; ++k) {
    const auto& t = f.m.topology.faces[static_cast<size_t>(k)];
    const auto& p = f.m.mesh.positions;
    const auto& p0 = p[static_cast<size_t>(t[0])];
    const auto& p1 = p[static_cast<size_t>(t[1])];
    const auto& p2 = p[static_cast<size_t>(t[2])];
    const Eigen::Vector3d a1(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
    const Eigen::Vector3d a2(p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]);
    for (Index v : t) a[v] += a1.cross(a2).norm() / 6;
  }
  return a;
}

bdflat::kernels::SparseMatrix laplacian(const Fixture& f) {
  return bdflat::cetm::energy_hessian(f.m.topology, f.e0,
                                      Eigen::VectorXd::Zero(f.m.topology.num_vertices));
}

double gauss_bonnet(const bdflat::mesh::Topology& topo, const std::vector<double>& theta) {
  double worst = 0;
  for (double r : bdflat::io::gauss_bonnet_residuals(topo, theta))
    worst = std::max(worst, std::fabs(r));
  return worst;
}

}  // namespace

TEST_CASE("cone_placement.solver.neumann_residual_and_mean_zero") {
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  const auto lap = laplacian(f);
  const Eigen::VectorXd a = areas(f);
  auto s = cp::ScaleFactorSolver::create(topo, lap, a);
  REQUIRE(s);
  // b = -K0: inconsistent on a sphere (Σ b = -4π); the solver projects it to
  // b - (Σb / A) a and solves L u = b_proj with area-weighted mean zero.
  const Eigen::VectorXd k0 = bdflat::curvature::gaussian_curvature(topo, f.e0);
  const Eigen::VectorXd b = -k0;
  REQUIRE(s->reset(std::vector<uint8_t>(static_cast<size_t>(topo.num_vertices), 0), b));
  CHECK(s->projected_sum()[0] == doctest::Approx(-4 * M_PI));
  const Eigen::VectorXd bp = b - (b.sum() / a.sum()) * a;
  CHECK((lap * s->u() - bp).lpNorm<Eigen::Infinity>() < 1e-11);
  CHECK(std::fabs(a.dot(s->u())) < 1e-12);
  CHECK(s->u().lpNorm<Eigen::Infinity>() > 0.1);  // not trivially zero
}

TEST_CASE("cone_placement.solver.dirichlet_matches_dense_solve_and_capacitance") {
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  const auto n = static_cast<size_t>(topo.num_vertices);
  const auto lap = laplacian(f);
  auto s = cp::ScaleFactorSolver::create(topo, lap, areas(f));
  REQUIRE(s);
  const Eigen::VectorXd b = -bdflat::curvature::gaussian_curvature(topo, f.e0);
  const std::vector<Index> cones = {3, 17, 30, 44};
  // Dense reference: L restricted to the free vertices, cones at u = 0.
  std::vector<Index> free_idx;
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (std::find(cones.begin(), cones.end(), v) == cones.end()) free_idx.push_back(v);
  }
  const Eigen::MatrixXd dense = Eigen::MatrixXd(lap);
  const auto m = static_cast<Eigen::Index>(free_idx.size());
  Eigen::MatrixXd red(m, m);
  Eigen::VectorXd rb(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    rb[i] = b[free_idx[static_cast<size_t>(i)]];
    for (Eigen::Index j = 0; j < m; ++j) {
      red(i, j) = dense(free_idx[static_cast<size_t>(i)], free_idx[static_cast<size_t>(j)]);
    }
  }
  const Eigen::VectorXd ref = red.ldlt().solve(rb);

  SUBCASE("refactored with the cones as Dirichlet vertices") {
    std::vector<uint8_t> d(n, 0);
    for (Index c : cones) d[static_cast<size_t>(c)] = 1;
    REQUIRE(s->reset(d, b));
  }
  SUBCASE("first cone refactored, the rest by capacitance updates") {
    std::vector<uint8_t> d(n, 0);
    d[static_cast<size_t>(cones[0])] = 1;
    REQUIRE(s->reset(d, b));
    for (size_t k = 1; k < cones.size(); ++k) REQUIRE(s->add_dirichlet(cones[k]));
    CHECK(s->num_added() == 3);
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    CHECK(s->u()[free_idx[static_cast<size_t>(i)]] == doctest::Approx(ref[i]).epsilon(1e-9));
  }
  for (Index c : cones) CHECK(s->u()[c] == 0.0);
  // The induced cone curvatures absorb all of Gauss-Bonnet: Σ (K0 + L u) over cones = 4π.
  const Eigen::VectorXd k =
      bdflat::curvature::gaussian_curvature(topo, f.e0) + s->curvature_change();
  double sum = 0;
  for (Index c : cones) sum += k[c];
  CHECK(sum == doctest::Approx(4 * M_PI).epsilon(1e-10));
}

TEST_CASE("cone_placement.place.closed_meshes_gauss_bonnet_exact") {
  for (const std::string name :
       {"cube_grid.obj", "cube.obj", "octahedron.off", "tetrahedron.obj", "torus.obj"}) {
    CAPTURE(name);
    const Fixture f = load(name);
    const auto& topo = f.m.topology;
    auto r = cp::place_cones(topo, f.e0, flat_targets(topo), cp::Settings{.cone_sigma = 1.5});
    REQUIRE(r);
    CHECK(gauss_bonnet(topo, r->theta_hat) < 1e-12);
    CHECK(r->gauss_bonnet_residual < 1e-12);
    if (topo.genus() == 0) CHECK(r->cones.size() >= 3);  // a sphere needs >= 3 valid cones
    for (const cp::Cone& c : r->cones) {
      CHECK(c.angle >= cp::kMinConeAngle);
      CHECK(c.angle <= cp::kMaxConeAngle);
      CHECK(r->theta_hat[static_cast<size_t>(c.vertex)] == c.angle);
      if (topo.num_vertices < 10) continue;  // tiny meshes may need adjacent cones
      for (Index w : bdflat::mesh::vertex_neighbors(topo, c.vertex)) {
        for (const cp::Cone& o : r->cones) CHECK(o.vertex != w);  // no adjacent cones
      }
    }
    // Unquantized: the re-solve with the final angles is the greedy's solution up to a
    // constant, so the ranges agree.
    CHECK(r->final_log_range == doctest::Approx(r->log_range).epsilon(1e-8));
    if (r->stop == cp::StopReason::kTargetReached) {
      CHECK(r->final_log_range <= r->target_log_range + 1e-12);
    }
  }
}

TEST_CASE("cone_placement.place.cube_corners_with_quantum") {
  // The cube's curvature sits at its 8 corners (π/2 each): with Q = π/2 the placement puts
  // 8 cones of angle 3π/2 there.
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  auto r = cp::place_cones(topo, f.e0, flat_targets(topo),
                           cp::Settings{.cone_sigma = 1.2, .quantum = M_PI / 2});
  REQUIRE(r);
  const Eigen::VectorXd k0 = bdflat::curvature::gaussian_curvature(topo, f.e0);
  CHECK(r->cones.size() == 8);
  for (const cp::Cone& c : r->cones) {
    const double steps = c.angle / (M_PI / 2);
    CHECK(std::fabs(steps - std::round(steps)) < 1e-12);
    CHECK(c.angle == doctest::Approx(1.5 * M_PI));
    CHECK(k0[c.vertex] == doctest::Approx(M_PI / 2));
  }
  CHECK(gauss_bonnet(topo, r->theta_hat) < 1e-12);
  CHECK(r->final_log_range < 1e-9);  // the corners are exactly the cube's cones
}

TEST_CASE("cone_placement.place.max_cones_and_errors") {
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  auto r = cp::place_cones(topo, f.e0, flat_targets(topo),
                           cp::Settings{.cone_sigma = 1.01, .max_cones = 5});
  REQUIRE(r);
  CHECK(r->cones.size() <= 5);
  CHECK(r->stop == cp::StopReason::kMaxCones);
  CHECK(r->log_range > r->target_log_range);
  // Two cones cannot both stay above π/4 on a sphere (Σ K = 4π): a clear error.
  auto bad = cp::place_cones(topo, f.e0, flat_targets(topo), cp::Settings{.max_cones = 2});
  REQUIRE(!bad);
  CHECK(bad.error().message.find("allow more cones") != std::string::npos);
  CHECK(!cp::Settings{.cone_sigma = 1.0}.validate());
  CHECK(!cp::Settings{.quantum = 1.0}.validate());  // 2π / 1 is not an integer
  CHECK(cp::Settings{.quantum = M_PI / 2}.validate());
}

TEST_CASE("cone_placement.place.boundary_stays_free_and_given_cones_kept") {
  const Fixture f = load("grid_disk.obj");
  const auto& topo = f.m.topology;
  auto r = cp::place_cones(topo, f.e0, flat_targets(topo), cp::Settings{.cone_sigma = 1.01});
  REQUIRE(r);
  for (size_t v = 0; v < r->theta_hat.size(); ++v) {
    if (topo.vertex_on_boundary[v] != 0) CHECK(std::isnan(r->theta_hat[v]));
  }
  for (const cp::Cone& c : r->cones)
    CHECK(topo.vertex_on_boundary[static_cast<size_t>(c.vertex)] == 0);

  // Given cones on a closed mesh (not satisfying Gauss-Bonnet alone) are kept; the placed
  // ones complete it.
  const Fixture g = load("cube_grid.obj");
  const Eigen::VectorXd k0 = bdflat::curvature::gaussian_curvature(g.m.topology, g.e0);
  std::vector<double> given = flat_targets(g.m.topology);
  Index corner = bdflat::mesh::kInvalid;
  for (Index v = 0; v < g.m.topology.num_vertices && corner < 0; ++v) {
    if (std::fabs(k0[v] - M_PI / 2) < 1e-9) corner = v;
  }
  REQUIRE(corner >= 0);
  given[static_cast<size_t>(corner)] = 1.5 * M_PI;
  auto rg = cp::place_cones(g.m.topology, g.e0, given, cp::Settings{.quantum = M_PI / 2});
  REQUIRE(rg);
  CHECK(rg->theta_hat[static_cast<size_t>(corner)] == 1.5 * M_PI);
  for (const cp::Cone& c : rg->cones) CHECK(c.vertex != corner);
  CHECK(gauss_bonnet(g.m.topology, rg->theta_hat) < 1e-12);
}

TEST_CASE("cone_placement.angles.quantization_keeps_gauss_bonnet") {
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  // Four cones with angles off the grid that sum to the right total (Σ θ = 4·2π − 4π).
  std::vector<double> theta = flat_targets(topo);
  const std::vector<Index> placed = {0, 10, 20, 40};
  // Rounded to the nearest multiples of π/2 they sum to 4.5π: one cone moves down a step,
  // the one farthest above its exact angle (vertex 0: 3π/2 - 4.0).
  const double th[4] = {4.0, 4.1, 3.3, 4 * M_PI - 11.4};
  for (size_t i = 0; i < 4; ++i) theta[static_cast<size_t>(placed[i])] = th[i];
  REQUIRE(gauss_bonnet(topo, theta) < 1e-12);
  int32_t clamped = -1;
  REQUIRE(cp::finalize_cone_angles(topo, placed, M_PI / 2, {cp::kMinConeAngle, cp::kMaxConeAngle},
                                   &theta, &clamped));
  CHECK(clamped == 0);
  for (Index c : placed) {
    const double steps = theta[static_cast<size_t>(c)] / (M_PI / 2);
    CHECK(std::fabs(steps - std::round(steps)) < 1e-12);
    CHECK(theta[static_cast<size_t>(c)] >= M_PI / 2);
  }
  CHECK(gauss_bonnet(topo, theta) < 1e-12);
  CHECK(theta[0] == doctest::Approx(M_PI));
  CHECK(theta[10] == doctest::Approx(1.5 * M_PI));
  CHECK(theta[20] == doctest::Approx(M_PI));
  CHECK(theta[40] == doctest::Approx(0.5 * M_PI));
  CHECK(cp::round_angle(0.1, M_PI / 2) == M_PI / 2);   // never 0
  CHECK(cp::round_angle(20.0, M_PI / 2) == 4 * M_PI);  // at most 4π
}

TEST_CASE("cone_placement.angles.clamping_keeps_gauss_bonnet") {
  const Fixture f = load("cube_grid.obj");
  const auto& topo = f.m.topology;
  // Eight cones (Σ θ = 8·2π − 4π): one above 4π, one below π/4; both are clamped, the six
  // others take the difference in equal shares (equal room).
  std::vector<double> theta = flat_targets(topo);
  const std::vector<Index> placed = {0, 10, 20, 30, 40, 50, 5, 15};
  const double rest = (12 * M_PI - 13.5) / 6;
  const double th[8] = {13.0, rest, rest, rest, rest, rest, rest, 0.5};
  for (size_t i = 0; i < 8; ++i) theta[static_cast<size_t>(placed[i])] = th[i];
  REQUIRE(gauss_bonnet(topo, theta) < 1e-12);
  int32_t clamped = 0;
  REQUIRE(cp::finalize_cone_angles(topo, placed, 0, {cp::kMinConeAngle, cp::kMaxConeAngle}, &theta,
                                   &clamped));
  CHECK(clamped == 2);
  CHECK(theta[0] == doctest::Approx(cp::kMaxConeAngle));
  CHECK(theta[15] == doctest::Approx(cp::kMinConeAngle));
  CHECK(theta[10] == doctest::Approx(theta[50]));
  CHECK(theta[10] > rest);
  for (Index c : placed) {
    CHECK(theta[static_cast<size_t>(c)] >= cp::kMinConeAngle - 1e-12);
    CHECK(theta[static_cast<size_t>(c)] <= cp::kMaxConeAngle + 1e-12);
  }
  CHECK(gauss_bonnet(topo, theta) < 1e-12);
}
