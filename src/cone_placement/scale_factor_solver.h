// Linearized conformal scale factors for cone placement [BCGB08 §3; SSP08 §3]: with
// lengths scaled by e^{u_v} at the vertices (squared lengths e_ij = e^{u_i+u_j} e0_ij, the
// CETM parametrization [CLW16 §8.2]) the curvature changes as dK/du = L, the cotangent
// Laplacian (the CETM Hessian). The scale factor of a metric with curvature K_hat then
// solves the Poisson (Yamabe) equation
//   L u = K_hat − K0   at every vertex whose curvature is prescribed,
//   u   = 0            at Dirichlet vertices (free boundary, cones): their equation is
//                      dropped and their curvature is the induced K0 + (L u).
// A component without a Dirichlet vertex is solved up to its constant: the right-hand side
// is projected to area-weighted zero sum (exact when the targets satisfy Gauss-Bonnet),
// one vertex is pinned and u is shifted to area-weighted mean zero.
// Cones are added without refactoring by the capacitance-matrix method: for the base
// system M0 (factored once) and added Dirichlet vertices A,
//   u = u0 + G α,  G = M0⁻¹ E_A,  G[A,:] α = −u0[A],
// which is the exact solution with A fixed to 0 (G[A,:] is a principal block of M0⁻¹,
// symmetric positive definite). Invariant: u() is zero on every Dirichlet vertex.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "kernels/expected.h"
#include "kernels/spd_factorization.h"
#include "mesh/mesh.h"

namespace bdflat::cone_placement {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t>;
using mesh::Index;

class ScaleFactorSolver {
 public:
  // laplacian: the full symmetric |V|x|V| cotangent Laplacian; vertex_area > 0 on
  // referenced vertices (the gauge weights). Analyzes the pattern once.
  static Expected<ScaleFactorSolver> create(const mesh::Topology& topo,
                                            const SparseMatrix& laplacian,
                                            const Eigen::VectorXd& vertex_area);

  // Factors the system with Dirichlet set `dirichlet` (1 = u fixed at 0; unreferenced
  // vertices are always Dirichlet) and solves it for b = K_hat − K0 (entries of Dirichlet
  // vertices ignored). Forgets the cones added since the previous reset.
  [[nodiscard]] Status reset(const std::vector<uint8_t>& dirichlet, const Eigen::VectorXd& b);
  // Fixes u_v = 0 as well (one solve with the current factor, no refactoring). v's
  // component must have a Dirichlet vertex of the last reset (component_pinned(v) false).
  [[nodiscard]] Status add_dirichlet(Index v);

  [[nodiscard]] const Eigen::VectorXd& u() const { return u_; }
  // L u: the curvature change the scale factors induce; K0 + L u is the new curvature.
  [[nodiscard]] Eigen::VectorXd curvature_change() const { return laplacian_ * u_; }
  // True if v's component had no Dirichlet vertex at the last reset (gauge: mean zero).
  [[nodiscard]] bool component_pinned(Index v) const;
  // Per component: Σ b (area-weighted projection removed it) at the last reset; 0 where
  // the component has a Dirichlet vertex. Non-zero means the targets violate Gauss-Bonnet.
  [[nodiscard]] const std::vector<double>& projected_sum() const { return projected_sum_; }
  [[nodiscard]] const std::vector<Index>& vertex_component() const { return component_; }
  [[nodiscard]] int32_t num_factorizations() const { return factorization_.num_factorizations(); }
  [[nodiscard]] int32_t num_added() const { return static_cast<int32_t>(added_.size()); }

 private:
  ScaleFactorSolver() = default;
  [[nodiscard]] Status update_solution();

  const mesh::Topology* topo_ = nullptr;
  SparseMatrix laplacian_;             // full L
  SparseMatrix system_;                // upper triangle of M0 (L with Dirichlet rows = I)
  Eigen::VectorXd base_values_;        // the values of upper(L) in system_'s pattern
  std::vector<Index> entry_row_;       // per stored entry of system_: its row
  std::vector<Index> entry_col_;       // ... and column
  Eigen::VectorXd area_;               // vertex areas (gauge weights)
  std::vector<Index> component_;       // per vertex; kInvalid if unreferenced
  std::vector<uint8_t> pinned_;        // per component: no Dirichlet vertex at reset
  std::vector<double> projected_sum_;  // per component
  kernels::SpdFactorization factorization_;
  Eigen::VectorXd u0_;        // M0⁻¹ b (gauge-shifted)
  std::vector<Index> added_;  // A
  Eigen::MatrixXd green_;     // G = M0⁻¹ E_A, one column per added vertex
  Eigen::VectorXd u_;
};

}  // namespace bdflat::cone_placement
