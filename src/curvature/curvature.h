// Discrete Gaussian curvature of a discrete metric (squared edge lengths e, one per
// edge of mesh::Topology) [CLW16 §5 Eq. 4] and its sparse Jacobian dK/de [CLW16 App. C]:
//   K(v) = 2π − Σ_corners α (interior v),  π − Σ α (boundary v),  0 for unreferenced v.
// Invariants: Σ_v K(v) = 2π χ (Gauss–Bonnet); J(e)·e = 0 (scale invariance, §7.1).
// The Jacobian keeps a FIXED sparsity pattern (cotangent-Laplacian like: row v has the
// edges of the faces around v) so the SCP loop can refill values without reallocating.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::curvature {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t>;
using mesh::Index;

// e[edge] = |p(v0) − p(v1)|² for every edge of `topo` (the start metric e0 [CLW16 §7]).
// Errors (kInvalidArgument) if positions.size() != topo.num_vertices.
[[nodiscard]] Expected<Eigen::VectorXd> squared_lengths_from_positions(
    const mesh::Topology& topo, const std::vector<mesh::Vec3>& positions);

// e0 of an input mesh: squared_lengths_from_positions, checked to be a metric. A face whose
// lengths fail the strict triangle inequality in double precision (a sliver thin enough to
// pass the mesh's area test, e.g. one vertex 1e-9 off the opposite edge) is a kInvalidMesh
// error naming the face and its vertices: no metric of the method can start from it.
[[nodiscard]] Expected<Eigen::VectorXd> input_metric(const mesh::Topology& topo,
                                                     const std::vector<mesh::Vec3>& positions);

// The smallest corner angle of the metric e (radians, π if there is no face) and its face.
struct SmallestCorner {
  double angle = 3.141592653589793;
  Index face = -1;
};
[[nodiscard]] SmallestCorner smallest_corner(const mesh::Topology& topo, const Eigen::VectorXd& e);

// The squared lengths of face f in chart order: l[k] = e[face_edges[f][k]].
[[nodiscard]] std::array<double, 3> face_squared_lengths(const mesh::Topology& topo,
                                                         const Eigen::VectorXd& e,
                                                         Index f);

// ok() iff e has one finite positive entry per edge and every face satisfies the strict
// triangle inequality; otherwise kInvalidArgument naming the first bad edge / face (with its
// vertices) and the metric::TriangleCheck result.
[[nodiscard]] Status check_metric(const mesh::Topology& topo, const Eigen::VectorXd& e);

// Σ of the corner angles at each vertex (0 for unreferenced vertices). e must be valid.
[[nodiscard]] Eigen::VectorXd angle_sums(const mesh::Topology& topo, const Eigen::VectorXd& e);

// Flat angle sum per vertex: 2π interior, π boundary, 0 unreferenced, so that
// K = flat_angle_sums − angle_sums.
[[nodiscard]] Eigen::VectorXd flat_angle_sums(const mesh::Topology& topo);

// K(v) per vertex [Eq. 4]. e must be valid (check_metric).
[[nodiscard]] Eigen::VectorXd gaussian_curvature(const mesh::Topology& topo,
                                                 const Eigen::VectorXd& e);

// max_v |K(v) − target(v)| over the vertices with constrained[v] = 1 that faces reference (0 if
// none): the curvature error of SCP and of least-change flattening. e must be valid.
[[nodiscard]] double max_curvature_error(const mesh::Topology& topo,
                                         const Eigen::VectorXd& e,
                                         const Eigen::VectorXd& target_curvature,
                                         const std::vector<uint8_t>& constrained);

// dK/de, |V| x |E|, with a pattern fixed at construction.
//   ∂K_v/∂l = −Σ_{faces f ∋ v} ∂α_{f,v}/∂l,  ∂α_k/∂l_k = 1/(4 Area),
//   ∂α_k/∂l_j = −cot α_i/(2 l_j) [CLW16 App. C]. Rows of unreferenced vertices are empty.
// Usage: CurvatureJacobian jac(topo); jac.update(e); use jac.matrix() / jac.curvature();
// later jac.update(e2) writes new values into the same arrays (no allocation after the
// first update). Per-face kernels run in parallel (kernels::parallel_for), accumulation is serial.
class CurvatureJacobian {
 public:
  explicit CurvatureJacobian(const mesh::Topology& topo);

  // Refills the values of matrix() and curvature() at metric e (must be valid; not
  // checked here for speed — use check_metric). Bit-identical at any thread count.
  void update(const Eigen::VectorXd& e);

  [[nodiscard]] const SparseMatrix& matrix() const { return jacobian_; }
  [[nodiscard]] const Eigen::VectorXd& curvature() const { return curvature_; }
  [[nodiscard]] Index num_nonzeros() const { return static_cast<Index>(jacobian_.nonZeros()); }

 private:
  const mesh::Topology* topo_;
  SparseMatrix jacobian_;          // compressed; values overwritten by update()
  std::vector<int32_t> scatter_;   // per face: 9 value slots, [3*corner + edge slot]
  Eigen::VectorXd flat_;           // 2π / π / 0 per vertex
  Eigen::VectorXd curvature_;      // K(e) of the last update
  std::vector<double> workspace_;  // per face: 3 angles + 9 angle derivatives
};

}  // namespace bdflat::curvature
