// SupernodalLdl: our own supernodal LDL' without pivoting for sparse symmetric quasidefinite
// matrices [[H, B'], [B, -D]] (H, D positive definite) given by their upper triangle (CSC), on
// CHOLMOD's symbolic analysis (supernodes, row patterns, postordered elimination tree) in the
// pivot order fill_reducing_order() gives (kernels/fill_ordering.h). Any symmetric order is
// stable for quasidefinite matrices (Vanderbei 1995), so the order is static.
// Numeric phase: left-looking supernodal (per supernode: gather of A, updates from its
// descendants in ascending order, blocked dense LDL' of the panel); independent subtrees run in
// parallel (kernels/thread_pool.h). Every supernode's arithmetic is the same whatever the schedule,
// so the factor is bit-identical at any thread count. Same contract as QuasidefiniteLdl: analyze
// once, factorize(values, expected negative pivots) per iteration, then solve().
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "kernels/spd_factorization.h"

namespace bdflat::kernels {

class SupernodalLdl {
 public:
  SupernodalLdl();
  ~SupernodalLdl();
  SupernodalLdl(const SupernodalLdl&) = delete;
  SupernodalLdl& operator=(const SupernodalLdl&) = delete;
  SupernodalLdl(SupernodalLdl&&) noexcept;
  SupernodalLdl& operator=(SupernodalLdl&&) noexcept;

  // Symbolic analysis of the pattern of `upper` (square, compressed, upper triangle incl. the
  // full diagonal) in the order fill_reducing_order(upper, ordering). Values are ignored.
  [[nodiscard]] FactorStatus analyze(const SparseMatrix& upper,
                                     Ordering ordering = Ordering::kMetis);
  // Numeric LDL' of `upper` (same pattern as analyzed). kNotPositiveDefinite when a pivot is
  // zero / not finite or the number of negative pivots != expected_negative.
  [[nodiscard]] FactorStatus factorize(const SparseMatrix& upper, int64_t expected_negative);
  // x = A^{-1} b and X = A^{-1} B with the current factor.
  [[nodiscard]] FactorStatus solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;
  [[nodiscard]] FactorStatus solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const;
  // The two halves of solve() (A = P' L D L' P): Y = L^{-1} P B (pivot order), then
  // X = P' L^{-T} D^{-1} Y (Y is overwritten). With them B' A^{-1} F = (L^{-1}PB)' D^{-1}
  // (L^{-1}PF), so a bordered solve needs only the forward half of its border columns.
  [[nodiscard]] FactorStatus solve_lower(const Eigen::MatrixXd& B, Eigen::MatrixXd& Y) const;
  [[nodiscard]] FactorStatus solve_upper(Eigen::MatrixXd& Y, Eigen::MatrixXd& X) const;
  // Y := D^{-1} Y (pivot order; n rows).
  void apply_inverse_pivots(Eigen::MatrixXd& Y) const;

  [[nodiscard]] bool analyzed() const noexcept;
  [[nodiscard]] bool factorized() const noexcept;
  [[nodiscard]] int32_t size() const noexcept;                 // n
  [[nodiscard]] double factor_nonzeros() const noexcept;       // stored entries of L (lower)
  [[nodiscard]] double factor_flops() const noexcept;          // flops of one factorization
  [[nodiscard]] int64_t num_negative_pivots() const noexcept;  // of the last factorization
  [[nodiscard]] int32_t num_analyses() const noexcept;
  [[nodiscard]] int32_t num_supernodes() const noexcept;
  // Subtrees factored concurrently before the serial top of the tree (0 before analyze).
  [[nodiscard]] int32_t num_parallel_subtrees() const noexcept;
  // Supernodes of the top factored on two threads (updates and trailing GEMMs in fixed halves).
  [[nodiscard]] int32_t num_split_supernodes() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bdflat::kernels
