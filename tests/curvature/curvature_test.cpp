// Tests for curvature/curvature.h: Gauss–Bonnet on procedural meshes of genus 0-3 with and
// without boundary under random conformal-like metrics, the Jacobian against central
// finite differences, J(e)·e = 0, fixed-pattern refills, unreferenced vertices, errors.
#include "curvature/curvature.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "curvature/test_meshes.h"
#include "kernels/parallel_for.h"
#include "mesh/topology.h"

namespace bdflat::curvature {
namespace {

mesh::Topology topology_of(const mesh::Mesh& m) {
  auto t = mesh::build_topology(m);
  REQUIRE_MESSAGE(t.has_value(), (t.has_value() ? "" : t.error().message));
  return std::move(t.value());
}

Eigen::VectorXd lengths_of(const mesh::Topology& topo, const mesh::Mesh& m) {
  auto e = squared_lengths_from_positions(topo, m.positions);
  REQUIRE(e.has_value());
  return e.value();
}

// l_ij *= exp(u_i + u_j), u uniform in [−amp, amp].
Eigen::VectorXd perturb(const mesh::Topology& topo,
                        Eigen::VectorXd e,
                        std::mt19937& rng,
                        double amp) {
  std::uniform_real_distribution<double> d(-amp, amp);
  std::vector<double> u(static_cast<size_t>(topo.num_vertices));
  for (double& x : u) x = d(rng);
  for (Index i = 0; i < topo.num_edges; ++i) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    e[i] *= std::exp(u[static_cast<size_t>(ev[0])] + u[static_cast<size_t>(ev[1])]);
  }
  return e;
}

struct Case {
  std::string name;
  mesh::Mesh mesh;
  int chi;
};

// Removes the first two faces (one quad of the generators): one more boundary loop, χ − 1.
mesh::Mesh punctured(mesh::Mesh m) {
  m.faces.erase(m.faces.begin(), m.faces.begin() + 2);
  return m;
}

std::vector<Case> cases() {
  return {{"tetrahedron", testmesh::tetrahedron(), 2},
          {"torus_with_hole", punctured(testmesh::torus(9, 6)), -1},
          {"genus2_with_hole", punctured(testmesh::voxel_genus(2)), -3},
          {"octahedron", testmesh::octahedron(), 2},
          {"grid_disk", testmesh::grid_disk(6), 1},
          {"cylinder", testmesh::cylinder(8, 3), 0},
          {"torus", testmesh::torus(12, 8), 0},
          {"genus1_voxel", testmesh::voxel_genus(1), 0},
          {"genus2_voxel", testmesh::voxel_genus(2), -2},
          {"genus3_voxel", testmesh::voxel_genus(3), -4}};
}

TEST_CASE("curvature.gauss_bonnet") {
  const unsigned seed = 4242u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  for (const Case& c : cases()) {
    CAPTURE(c.name);
    const mesh::Topology topo = topology_of(c.mesh);
    REQUIRE(topo.euler_characteristic() == c.chi);
    const Eigen::VectorXd e0 = lengths_of(topo, c.mesh);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd e = trial == 0 ? e0 : perturb(topo, e0, rng, 0.15);
      REQUIRE(check_metric(topo, e).has_value());
      const Eigen::VectorXd K = gaussian_curvature(topo, e);
      CHECK(std::abs(K.sum() - 2 * std::numbers::pi * c.chi) < 1e-11);
      // The Jacobian object computes the same curvature.
      CurvatureJacobian jac(topo);
      jac.update(e);
      CHECK((jac.curvature() - K).cwiseAbs().maxCoeff() < 1e-13);
      // Σ_v ∂K_v/∂e = 0 (Gauss–Bonnet holds for every metric).
      const Eigen::VectorXd colsum = Eigen::RowVectorXd::Ones(topo.num_vertices) * jac.matrix();
      CHECK(colsum.cwiseAbs().maxCoeff() < 1e-10 * (1.0 / e.minCoeff()));
    }
  }
  // A perturbed but non-conformal metric too: random per-edge scale within 1%.
  const mesh::Mesh m = testmesh::torus(10, 7);
  const mesh::Topology topo = topology_of(m);
  Eigen::VectorXd e = lengths_of(topo, m);
  std::uniform_real_distribution<double> d(0.99, 1.01);
  for (Index i = 0; i < topo.num_edges; ++i) e[i] *= d(rng);
  REQUIRE(check_metric(topo, e).has_value());
  CHECK(std::abs(gaussian_curvature(topo, e).sum()) < 1e-11);
}

TEST_CASE("curvature.max_curvature_error_reads_only_constrained_vertices") {
  const mesh::Mesh m = testmesh::grid_disk(4);
  const mesh::Topology topo = topology_of(m);
  const Eigen::VectorXd e = lengths_of(topo, m);
  Eigen::VectorXd target = gaussian_curvature(topo, e);
  std::vector<uint8_t> constrained(static_cast<size_t>(topo.num_vertices), 1);
  CHECK(max_curvature_error(topo, e, target, constrained) < 1e-14);
  target[3] += 0.25;  // constrained: counts
  target[7] -= 0.5;   // the largest, but left free below
  constrained[7] = 0;
  CHECK(max_curvature_error(topo, e, target, constrained) == doctest::Approx(0.25));
  std::fill(constrained.begin(), constrained.end(), 0);
  CHECK(max_curvature_error(topo, e, target, constrained) == 0.0);
}

TEST_CASE("curvature.jacobian_fd_and_scale_invariance") {
  std::mt19937 rng(77u);
  for (const Case& c : cases()) {
    if (c.mesh.num_faces() > 150) continue;
    CAPTURE(c.name);
    const mesh::Topology topo = topology_of(c.mesh);
    const Eigen::VectorXd e = perturb(topo, lengths_of(topo, c.mesh), rng, 0.1);
    CurvatureJacobian jac(topo);
    jac.update(e);
    const Eigen::MatrixXd J = Eigen::MatrixXd(jac.matrix());
    for (Index j = 0; j < topo.num_edges; ++j) {
      const double h = 1e-6 * e[j];
      Eigen::VectorXd ep = e, em = e;
      ep[j] += h;
      em[j] -= h;
      const Eigen::VectorXd fd =
          (gaussian_curvature(topo, ep) - gaussian_curvature(topo, em)) / (2 * h);
      CHECK((fd - J.col(j)).cwiseAbs().maxCoeff() < 1e-6 * (J.col(j).cwiseAbs().maxCoeff() + 1.0));
    }
    // J(e)·e = 0 [CLW16 §7.1].
    const Eigen::VectorXd Je = jac.matrix() * e;
    CHECK(Je.cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("curvature.jacobian_fixed_pattern_refill") {
  std::mt19937 rng(1u);
  const mesh::Mesh m = testmesh::grid_disk(8);
  const mesh::Topology topo = topology_of(m);
  const Eigen::VectorXd e0 = lengths_of(topo, m);
  CurvatureJacobian jac(topo);
  jac.update(e0);
  const double* values = jac.matrix().valuePtr();
  const Index nnz = jac.num_nonzeros();
  const Eigen::VectorXd e1 = perturb(topo, e0, rng, 0.1);
  jac.update(e1);
  CHECK(jac.matrix().valuePtr() == values);  // no reallocation
  CHECK(jac.num_nonzeros() == nnz);
  CurvatureJacobian fresh(topo);
  fresh.update(e1);
  CHECK((Eigen::MatrixXd(jac.matrix()) - Eigen::MatrixXd(fresh.matrix())).cwiseAbs().maxCoeff() ==
        0.0);
  // Sparsity: row v has exactly the edges of the faces around v (cotangent-Laplacian-like:
  // for an interior vertex of valence d, d spokes + d opposite edges).
  const mesh::Index v = 4 * 9 + 4;  // interior vertex (i, j) = (4, 4)
  int count = 0;
  for (int col = 0; col < jac.matrix().outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(jac.matrix(), col); it; ++it) count += it.row() == v;
  }
  CHECK(count == 12);
}

TEST_CASE("curvature.jacobian_thread_count_independent") {
  // 2·60² = 7200 faces: above kernels::kSerialThreshold, so update() runs in parallel.
  std::mt19937 rng(3u);
  const mesh::Mesh m = testmesh::grid_disk(60);
  const mesh::Topology topo = topology_of(m);
  const Eigen::VectorXd e = perturb(topo, lengths_of(topo, m), rng, 0.1);
  CurvatureJacobian a(topo), b(topo);
  {
    const kernels::ScopedNumThreads one(1);
    a.update(e);
  }
  {
    const kernels::ScopedNumThreads two(std::max(2, kernels::max_threads()));
    b.update(e);
  }
  // Same pattern, bit-identical values.
  REQUIRE(a.num_nonzeros() == b.num_nonzeros());
  CHECK(std::equal(a.matrix().valuePtr(), a.matrix().valuePtr() + a.num_nonzeros(),
                   b.matrix().valuePtr()));
  CHECK((a.curvature() - b.curvature()).cwiseAbs().maxCoeff() == 0.0);
  CHECK((a.curvature() - gaussian_curvature(topo, e)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("curvature.unreferenced_vertex_and_errors") {
  mesh::Mesh m = testmesh::octahedron();
  m.positions.push_back({5, 5, 5});  // vertex 6, unreferenced
  const mesh::Topology topo = topology_of(m);
  REQUIRE(topo.vertex_referenced[6] == 0);
  const Eigen::VectorXd e = lengths_of(topo, m);
  const Eigen::VectorXd K = gaussian_curvature(topo, e);
  CHECK(K[6] == 0.0);
  CHECK(K.sum() == doctest::Approx(4 * std::numbers::pi));
  CurvatureJacobian jac(topo);
  jac.update(e);
  CHECK(jac.matrix().row(6).norm() == 0.0);
  // Regular octahedron: every vertex has 4 angles of π/3, K = 2π − 4π/3 = 2π/3.
  for (int v = 0; v < 6; ++v) CHECK(K[v] == doctest::Approx(2 * std::numbers::pi / 3));

  Eigen::VectorXd bad = e;
  bad[0] = 100.0;
  const Status s = check_metric(topo, bad);
  REQUIRE_FALSE(s.has_value());
  CHECK(s.error().message.find("triangle inequality violated") != std::string::npos);
  CHECK(s.error().message.find("face ") != std::string::npos);
  bad = e;
  bad[3] = -1.0;
  REQUIRE_FALSE(check_metric(topo, bad).has_value());
  CHECK(check_metric(topo, bad).error().message.find("edge 3") != std::string::npos);
  CHECK_FALSE(check_metric(topo, Eigen::VectorXd::Ones(3)).has_value());
  CHECK_FALSE(squared_lengths_from_positions(topo, {{0, 0, 0}}).has_value());
}

}  // namespace
}  // namespace bdflat::curvature
