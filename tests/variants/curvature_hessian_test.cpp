// The second-order term of the SCP subproblem (BuilderSettings::curvature_hessian):
//   ½ w (x − x_l)ᵀ H₊ (x − x_l),  H_f = −Σ_k y_{v(f,k)} ∇²α_k per face, PSD-projected.
// Checked against an independent evaluation: each face's Hessian by central second
// differences of metric::corner_angles (not angle_hessians), projected with its own
// eigen-decomposition, and the quadratic form summed face by face; the objective
// ½xᵀPx + qᵀx + c with the term minus the one without must equal it at arbitrary points.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "curvature/curvature.h"
#include "metric/angles.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

double objective(const ipm::Problem& p, const Eigen::VectorXd& x) {
  const Eigen::VectorXd px = p.P.selfadjointView<Eigen::Upper>() * x;
  return 0.5 * x.dot(px) + p.q.dot(x) + p.objective_offset;
}

// −Σ_k y_k α_k(l) of one face, y_k = 0 at unconstrained corners.
double face_curvature_term(const std::array<double, 3>& l, const Eigen::Vector3d& y) {
  const std::array<double, 3> a = metric::corner_angles(l);
  return -(y[0] * a[0] + y[1] * a[1] + y[2] * a[2]);
}

// ½ w Σ_f d_fᵀ H₊_f d_f, d = x − x_l on the face's edges, H_f by finite differences.
double expected_term(const mesh::Topology& topo,
                     const Eigen::VectorXd& x_l,
                     const Eigen::VectorXd& x,
                     const Eigen::VectorXd& y_vertex,
                     double w) {
  double sum = 0.0;
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const std::array<double, 3> l = curvature::face_squared_lengths(topo, x_l, f);
    Eigen::Vector3d y;
    for (int k = 0; k < 3; ++k) y[k] = y_vertex[topo.faces[fs][static_cast<size_t>(k)]];
    Eigen::Matrix3d h;
    for (int j = 0; j < 3; ++j) {
      for (int m = 0; m < 3; ++m) {
        const double hj = 1e-4 * l[static_cast<size_t>(j)], hm = 1e-4 * l[static_cast<size_t>(m)];
        auto at = [&](double sj, double sm) {
          std::array<double, 3> p = l;
          p[static_cast<size_t>(j)] += sj * hj;
          p[static_cast<size_t>(m)] += sm * hm;
          return face_curvature_term(p, y);
        };
        h(j, m) = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4 * hj * hm);
      }
    }
    h = (0.5 * (h + h.transpose())).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h);
    const Eigen::Matrix3d hp = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                               eig.eigenvectors().transpose();
    Eigen::Vector3d d;
    for (int j = 0; j < 3; ++j) {
      const int32_t e = topo.face_edges[fs][static_cast<size_t>(j)];
      d[j] = x[e] - x_l[e];
    }
    sum += 0.5 * w * d.dot(hp * d);
  }
  return sum;
}

}  // namespace

TEST_CASE("variants.curvature_hessian.settings") {
  CHECK(variants::BuilderSettings{.curvature_hessian = 1.0}.validate());
  CHECK(!variants::BuilderSettings{.curvature_hessian = -1.0}.validate());
  CHECK(!variants::BuilderSettings{.curvature_hessian = NAN}.validate());
  CHECK(!variants::BuilderSettings{.curvature_hessian = INFINITY}.validate());
  CHECK(!variants::BuilderSettings{.hard_curvature = true, .curvature_hessian = 1.0}.validate());
  CHECK(!variants::BuilderSettings{.min_change = true, .curvature_hessian = 1.0}.validate());
}

TEST_CASE("variants.curvature_hessian.objective_term") {
  testing::BumpyDisk d(0.4);
  const double w = 0.7;
  Eigen::VectorXd e_l = d.e0;
  for (Eigen::Index k = 0; k < e_l.size(); k += 3) e_l[k] *= 1.03;
  const auto in = testing::builder_input(d.topo, d.e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  auto plain = variants::ProblemBuilder::create(in, {.variant = Variant::kV1});
  auto hess =
      variants::ProblemBuilder::create(in, {.variant = Variant::kV1, .curvature_hessian = w});
  REQUIRE(plain);
  REQUIRE(hess);
  const int32_t nc = hess->num_constrained();
  REQUIRE(nc > 2);
  // Multipliers of both signs (per constrained vertex, ascending vertex order).
  Eigen::VectorXd y(nc), y_vertex = Eigen::VectorXd::Zero(d.topo.num_vertices);
  for (int32_t c = 0, v = 0; v < d.topo.num_vertices; ++v) {
    if (!in.constrained[static_cast<size_t>(v)]) continue;
    y[c] = (c % 3 == 0 ? -1.0 : 1.0) * (0.5 + 0.1 * c);
    y_vertex[v] = y[c];
    ++c;
  }
  CHECK(!hess->set_curvature_multipliers(Eigen::VectorXd::Ones(nc + 1)));
  CHECK(!hess->set_curvature_multipliers(Eigen::VectorXd::Constant(nc, NAN)));

  // Before any multipliers are set the term is absent.
  REQUIRE(plain->linearize(e_l));
  REQUIRE(hess->linearize(e_l));
  const Eigen::VectorXd x_l = hess->point_at(e_l);
  Eigen::VectorXd x = x_l;
  for (Eigen::Index k = 0; k < x.size(); ++k) x[k] *= 1.0 + 0.02 * double(k % 5) - 0.03;
  CHECK(objective(hess->problem(), x) ==
        doctest::Approx(objective(plain->problem(), x)).epsilon(1e-12));

  REQUIRE(hess->set_curvature_multipliers(y));
  const ipm::Problem before = hess->problem();
  REQUIRE(hess->linearize(e_l));
  CHECK(hess->problem().same_pattern(before));
  double largest = 0.0;
  for (double s : {1.0, 0.5, -0.8}) {
    Eigen::VectorXd xs = x_l + s * (x - x_l);
    const double expect = expected_term(d.topo, x_l, xs, y_vertex, w);
    largest = std::max(largest, expect);
    CHECK(objective(hess->problem(), xs) - objective(plain->problem(), xs) ==
          doctest::Approx(expect).epsilon(1e-5));
  }
  CHECK(largest > 1e-6);  // the points see a nonzero term
  // Zero at x_l, and unchanged after relinearizing at the same point (no accumulation).
  CHECK(objective(hess->problem(), x_l) ==
        doctest::Approx(objective(plain->problem(), x_l)).epsilon(1e-12));
  REQUIRE(hess->linearize(e_l));
  CHECK(objective(hess->problem(), x) - objective(plain->problem(), x) ==
        doctest::Approx(expected_term(d.topo, x_l, x, y_vertex, w)).epsilon(1e-5));
  // The multipliers read back from a dual vector: y = z₊ − z₋ of each vertex's two rows.
  Eigen::VectorXd z = Eigen::VectorXd::Zero(hess->problem().G.rows());
  for (int32_t c = 0; c < nc; ++c) {
    z[2 * c] = 2.0 + c;
    z[2 * c + 1] = 1.0;
  }
  const Eigen::VectorXd back = hess->curvature_multipliers(z);
  REQUIRE(back.size() == nc);
  for (int32_t c = 0; c < nc; ++c) CHECK(back[c] == doctest::Approx(1.0 + c));
}
