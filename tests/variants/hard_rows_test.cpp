// Hard curvature rows (Eq. 12/13) on a closed, fully constrained mesh [CLW16 §7.1, App. C]:
// Gauss–Bonnet makes Σ_v K_v(e) constant, so the curvature rows sum to zero and one of them is
// left out of A (else A is rank deficient and the IPM's KKT system singular). Checked against
// finite differences of curvature::gaussian_curvature and a dense eigen-decomposition.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "curvature/curvature.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

struct Torus {
  mesh::Mesh mesh = testing::torus_grid(6, 5);
  mesh::Topology topo = *mesh::build_topology(mesh);
  variants::BuilderInput input() const {  // the curved ring torus, every vertex flat
    variants::BuilderInput in;
    in.topology = &topo;
    in.e0 = testing::squared_lengths(topo, mesh);
    in.target_curvature = Eigen::VectorXd::Zero(topo.num_vertices);
    in.constrained.assign(static_cast<size_t>(topo.num_vertices), 1);
    in.bounds = *variants::effective_bounds(Variant::kV1, {}, topo.num_faces);
    return in;
  }
};

}  // namespace

TEST_CASE("variants.hard_rows.gauss_bonnet_row_left_out_on_closed_mesh") {
  Torus t;
  const variants::BuilderInput in = t.input();
  const mesh::Index nv = t.topo.num_vertices;
  // The premise, by central differences of K along random directions: Σ_v dK_v = 0.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd d(in.e0.size());
  for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = u(rng) * in.e0[k];
  const double h = 1e-6;
  const Eigen::VectorXd dK = (curvature::gaussian_curvature(t.topo, in.e0 + h * d) -
                              curvature::gaussian_curvature(t.topo, in.e0 - h * d)) /
                             (2 * h);
  CHECK(dK.cwiseAbs().maxCoeff() > 0.1);
  CHECK(std::abs(dK.sum()) < 1e-7);

  auto hard = variants::ProblemBuilder::create(in, {.hard_curvature = true});
  REQUIRE(hard);
  REQUIRE(hard->linearize(in.e0));
  const ipm::Problem& p = hard->problem();
  CHECK(hard->num_constrained() == nv);
  REQUIRE(p.A.rows() == nv - 1);  // the row of the last vertex is left out
  // b = r = K0 − K(e0) on the kept vertices; the left-out residual is −Σ of the kept ones.
  const Eigen::VectorXd K = curvature::gaussian_curvature(t.topo, in.e0);
  for (mesh::Index v = 0; v + 1 < nv; ++v) CHECK(p.b[v] == doctest::Approx(-K[v]).epsilon(1e-12));
  CHECK(-K[nv - 1] == doctest::Approx(-p.b.sum()).scale(1.0).epsilon(1e-10));
  // The kept rows are J's (solver units: J·scale), against the finite differences above...
  const Eigen::VectorXd Ad = p.A.leftCols(t.topo.num_edges) * (d / hard->scale());
  for (mesh::Index v = 0; v + 1 < nv; ++v) {
    CHECK(Ad[v] == doctest::Approx(dK[v]).epsilon(1e-5).scale(1.0));
  }
  // ... and independent: A Aᵀ is well conditioned, while the full J (the left-out row being
  // −Σ of the others) has a zero eigenvalue.
  const Eigen::MatrixXd Ad_dense = Eigen::MatrixXd(p.A.leftCols(t.topo.num_edges));
  Eigen::MatrixXd Jfull(nv, Ad_dense.cols());
  Jfull.topRows(nv - 1) = Ad_dense;
  Jfull.row(nv - 1) = -Ad_dense.colwise().sum();
  const Eigen::VectorXd ev_a =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ad_dense * Ad_dense.transpose()).eigenvalues();
  const Eigen::VectorXd ev_j =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Jfull * Jfull.transpose()).eigenvalues();
  CHECK(ev_a.minCoeff() > 1e-6 * ev_a.maxCoeff());
  CHECK(std::abs(ev_j.minCoeff()) < 1e-12 * ev_j.maxCoeff());

  // Soft mode keeps every row (the ∞-norm term needs no independence).
  auto soft = variants::ProblemBuilder::create(in, {});
  REQUIRE(soft);
  CHECK(soft->problem().A.rows() == 0);
  CHECK(soft->problem().cones.nonneg >= 2 * nv);
}

TEST_CASE("variants.hard_rows.boundary_or_free_vertex_keeps_every_row") {
  // A disk (free boundary) and a torus with one unconstrained vertex: no implied row.
  testing::BumpyDisk disk(0.4);
  const auto din = testing::builder_input(disk.topo, disk.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  auto bd = variants::ProblemBuilder::create(din, {.hard_curvature = true});
  REQUIRE(bd);
  CHECK(bd->problem().A.rows() == bd->num_constrained());
  Torus t;
  variants::BuilderInput in = t.input();
  in.constrained[7] = 0;
  auto bt = variants::ProblemBuilder::create(in, {.hard_curvature = true});
  REQUIRE(bt);
  CHECK(bt->num_constrained() == t.topo.num_vertices - 1);
  CHECK(bt->problem().A.rows() == bt->num_constrained());
}
