// QuasidefiniteLdl: RAII wrapper of MUMPS (sequential, double) LDL' of a sparse symmetric
// quasidefinite matrix [[H, B'], [B, -D]] (H, D positive definite) given by its upper
// triangle (CSC). No numerical pivoting (CNTL(1) = 0): the static pivot order given to the
// analysis (our own METIS / nested-dissection / AMD order, kernels/fill_ordering.h, passed as
// ICNTL(7) = 1) is kept, which is stable for quasidefinite matrices
// (Vanderbei 1995). Contract: analyze(pattern) once, factorize(values, expected negative pivots)
// per iteration with the SAME pattern, then solve(). Inertia is checked: a factor whose number of
// negative pivots differs from the expected count is reported kNotPositiveDefinite.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "kernels/spd_factorization.h"

namespace bdflat::kernels {

class QuasidefiniteLdl {
 public:
  QuasidefiniteLdl();
  ~QuasidefiniteLdl();
  QuasidefiniteLdl(const QuasidefiniteLdl&) = delete;
  QuasidefiniteLdl& operator=(const QuasidefiniteLdl&) = delete;
  QuasidefiniteLdl(QuasidefiniteLdl&&) noexcept;
  QuasidefiniteLdl& operator=(QuasidefiniteLdl&&) noexcept;

  // Symbolic analysis of the pattern of `upper` (square, compressed, upper triangle incl. the
  // full diagonal) in the pivot order fill_reducing_order(upper, ordering). Values are
  // ignored. Replaces any previous one.
  [[nodiscard]] FactorStatus analyze(const SparseMatrix& upper,
                                     Ordering ordering = Ordering::kMetis);
  // Numeric LDL' of `upper` (same pattern as analyzed). kNotPositiveDefinite when the
  // factor has a zero pivot or a number of negative pivots != expected_negative.
  [[nodiscard]] FactorStatus factorize(const SparseMatrix& upper, int64_t expected_negative);
  // x = A^{-1} b (sizes n) and X = A^{-1} B (column by column) with the current factor.
  [[nodiscard]] FactorStatus solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  [[nodiscard]] FactorStatus solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X);

  [[nodiscard]] bool analyzed() const noexcept;
  [[nodiscard]] bool factorized() const noexcept;
  [[nodiscard]] int32_t size() const noexcept;                 // n
  [[nodiscard]] double factor_nonzeros() const noexcept;       // nnz(L) estimated by the analysis
  [[nodiscard]] double factor_flops() const noexcept;          // flops of the last factorization
  [[nodiscard]] int64_t num_negative_pivots() const noexcept;  // of the last factorization
  [[nodiscard]] int32_t num_analyses() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bdflat::kernels
