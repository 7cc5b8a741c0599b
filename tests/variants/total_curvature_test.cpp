// The total-curvature rows of the soft V1 subproblem (BuilderSettings::total_curvature_factor):
// the row equals the derivative of Σ_c K_c (central differences of
// curvature::gaussian_curvature), exists only where some referenced vertex is free, and the
// IPM's solution meets |Σ_c (r_c − J_c x)| ≤ κ u, which the per-vertex rows alone do not imply
// (without the rows the bumpy disk's solution breaks it: its interior curvature has one sign).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

constexpr double kFactor = 0.5;

// Σ over the constrained vertices of K(e).
double constrained_sum(const mesh::Topology& topo,
                       const Eigen::VectorXd& e,
                       const std::vector<uint8_t>& constrained) {
  const Eigen::VectorXd K = curvature::gaussian_curvature(topo, e);
  double s = 0;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (constrained[static_cast<size_t>(v)]) s += K[v];
  }
  return s;
}

// Row `row` of G as a dense vector.
Eigen::VectorXd g_row(const ipm::Problem& p, int32_t row) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(p.G.cols());
  for (int32_t col = 0; col < p.G.outerSize(); ++col) {
    for (ipm::SparseMatrix::InnerIterator it(p.G, col); it; ++it) {
      if (it.row() == row) out[col] = it.value();
    }
  }
  return out;
}

}  // namespace

TEST_CASE("variants.total_curvature.row_is_the_derivative_of_the_constrained_sum") {
  const testing::BumpyDisk d(0.4, 6);
  const variants::BuilderInput in =
      testing::builder_input(d.topo, d.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  auto b = variants::ProblemBuilder::create(in, {.total_curvature_factor = kFactor});
  REQUIRE(b);
  auto lin = b->linearize(d.e0);
  REQUIRE(lin);
  const int32_t row = b->total_curvature_row();
  REQUIRE(row >= 0);
  const ipm::Problem& p = b->problem();
  const Eigen::VectorXd plus = g_row(p, row), minus = g_row(p, row + 1);
  const int32_t ne = d.topo.num_edges, u = b->layout().u;
  // Independent: d/dt Σ_c K_c(e0 + t·w) by central differences, against the row in e units
  // (the row is in solver units x = e / scale: ∂/∂e = row / scale).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd w(ne);
    for (int32_t k = 0; k < ne; ++k) w[k] = unit(rng) * d.e0[k];
    const double h = 1e-6;
    const double fd = (constrained_sum(d.topo, d.e0 + h * w, in.constrained) -
                       constrained_sum(d.topo, d.e0 - h * w, in.constrained)) /
                      (2 * h);
    const double row_dot = plus.head(ne).dot(w) / b->scale();
    CHECK(std::abs(fd) > 1e-3);
    CHECK(row_dot == doctest::Approx(fd).epsilon(1e-6));
  }
  CHECK((minus.head(ne) + plus.head(ne)).cwiseAbs().maxCoeff() == 0.0);
  // Entries only at the edges of faces with a free (boundary) vertex.
  std::vector<uint8_t> near_free(static_cast<size_t>(ne), 0);
  for (mesh::Index f = 0; f < d.topo.num_faces; ++f) {
    bool free = false;
    for (mesh::Index v : d.topo.faces[static_cast<size_t>(f)]) {
      free = free || !in.constrained[static_cast<size_t>(v)];
    }
    if (!free) continue;
    for (mesh::Index e : d.topo.face_edges[static_cast<size_t>(f)]) {
      near_free[static_cast<size_t>(e)] = 1;
    }
  }
  int32_t pattern = 0, outside = 0;
  for (int32_t col = 0; col < p.G.outerSize(); ++col) {
    for (ipm::SparseMatrix::InnerIterator it(p.G, col); it; ++it) {
      if (it.row() != row || col >= ne) continue;
      ++pattern;
      if (!near_free[static_cast<size_t>(col)]) ++outside;
    }
  }
  CHECK(pattern > 0);
  CHECK(outside == 0);
  CHECK(pattern < ne);  // interior edges away from the boundary carry no entry
  // h = Σ_c r_c = −Σ_c K_c(e0) (K0 = 0); the u coefficient is −κ.
  const double sum_r = -constrained_sum(d.topo, d.e0, in.constrained);
  CHECK(p.h[row] == doctest::Approx(sum_r).epsilon(1e-12));
  CHECK(p.h[row + 1] == doctest::Approx(-sum_r).epsilon(1e-12));
  const double kappa = kFactor * std::max(1.0, std::abs(sum_r) / lin->residual_inf);
  CHECK(std::abs(sum_r) / lin->residual_inf > 2.0);  // the interior curvature has one sign
  CHECK(plus[u] == doctest::Approx(-kappa).epsilon(1e-12));
  CHECK(minus[u] == doctest::Approx(-kappa).epsilon(1e-12));
}

TEST_CASE("variants.total_curvature.only_for_soft_v1_with_free_vertices") {
  const testing::BumpyDisk d(0.4, 4);
  for (Variant v : {Variant::kV2, Variant::kV3, Variant::kV4}) {
    CAPTURE(variants::to_string(v));
    auto b = variants::ProblemBuilder::create(
        testing::builder_input(d.topo, d.e0, v, {}, {1.0, 0.0, 0.0}),
        {.variant = v, .total_curvature_factor = kFactor});
    REQUIRE(b);
    CHECK(b->total_curvature_row() == -1);
  }
  const variants::BuilderInput in =
      testing::builder_input(d.topo, d.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  CHECK(variants::ProblemBuilder::create(in, {})->total_curvature_row() == -1);  // factor 0
  CHECK(variants::ProblemBuilder::create(
            in, {.hard_curvature = true, .total_curvature_factor = kFactor})
            ->total_curvature_row() == -1);
  CHECK(
      variants::ProblemBuilder::create(in, {.min_change = true, .total_curvature_factor = kFactor})
          ->total_curvature_row() == -1);
  variants::BuilderInput all = in;  // every vertex constrained: Σ_c K_c is fixed
  all.constrained.assign(all.constrained.size(), 1);
  all.target_curvature = curvature::gaussian_curvature(d.topo, d.e0);
  CHECK(variants::ProblemBuilder::create(all, {.total_curvature_factor = kFactor})
            ->total_curvature_row() == -1);
  CHECK(!variants::BuilderSettings{.total_curvature_factor = -1.0}.validate());
  CHECK(!variants::BuilderSettings{.total_curvature_factor = NAN}.validate());
}

TEST_CASE("variants.total_curvature.solution_keeps_the_linearized_sum_within_kappa_u") {
  const testing::BumpyDisk d(0.4, 6);
  const variants::BuilderInput in =
      testing::builder_input(d.topo, d.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  curvature::CurvatureJacobian jac(d.topo);
  jac.update(d.e0);  // dK/de at e0, in e units
  // |Σ_c (r_c − J_c (e − e0))| and κ u at the subproblem's solution, from the curvature
  // Jacobian (not the builder's rows).
  auto measure = [&](double factor, double* sum_model, double* kappa_u) {
    // λ of 0.01·E/‖r‖∞ instead of 100: the solution keeps a residual u > 0 (with the default
    // λ this small disk's subproblem meets its linearization exactly, u = 0).
    auto b = variants::ProblemBuilder::create(
        in, {.lambda_factor = 0.01, .proximal_weight = 3e-4, .total_curvature_factor = factor});
    REQUIRE(b);
    auto lin = b->linearize(d.e0);
    REQUIRE(lin);
    ipm::Solver solver;
    auto res = solver.solve(b->problem());
    REQUIRE(res);
    REQUIRE(res->status == ipm::Status::kSolved);
    const Eigen::VectorXd e = b->edge_lengths(res->x);
    const Eigen::VectorXd dK = jac.matrix() * (e - d.e0);
    double s = 0;
    for (mesh::Index v = 0; v < d.topo.num_vertices; ++v) {
      if (in.constrained[static_cast<size_t>(v)]) s += -jac.curvature()[v] - dK[v];
    }
    const double sum_r = -constrained_sum(d.topo, d.e0, in.constrained);
    *sum_model = std::abs(s);
    *kappa_u = kFactor * std::max(1.0, std::abs(sum_r) / lin->residual_inf) * res->x[b->layout().u];
  };
  double with_rows = 0, bound_with = 0, without = 0, bound_without = 0;
  measure(kFactor, &with_rows, &bound_with);
  measure(0.0, &without, &bound_without);
  INFO("with rows " << with_rows << " <= " << bound_with << ", without " << without << " vs "
                    << bound_without);
  CHECK(bound_with > 1e-3);
  CHECK(with_rows <= bound_with + 1e-6);
  CHECK(without > 1.5 * bound_without);  // not implied by the per-vertex rows
}
