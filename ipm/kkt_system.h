// KktSystem: solves the (unregularized) KKT system of one IPM iteration
//   [ P  A'  G'  ] [dx]   [rx]
//   [ A  0   0   ] [dy] = [ry]
//   [ G  0  -W^2 ] [dz]   [rz]
// by eliminating dz = W^{-2}(G dx - rz) into the SPD normal matrix
//   H = P + G'W^{-2}G + delta I      (sum of per-block contributions G_b' W_b^{-2} G_b)
// whose sparse part (x variables that are not dense columns) is factored by CHOLMOD with
// the symbolic analysis done once in setup(). Dense columns of G and the rows of A form a
// border of width k: with B = [H_sd, A_s'], C = [[H_dd + delta, A_d'], [A_d, -delta]] the
// Schur complement S = C - B' H_ss^{-1} B (k x k, dense LU) needs k extra solves per
// factorization. Every solve is refined against the unregularized KKT residual.
// Invariant: values are refilled through a GatherMap computed once per pattern.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>
#include <vector>

#include "ipm/cones.h"
#include "ipm/problem.h"
#include "ipm/result.h"
#include "ipm/settings.h"
#include "kernels/fixed_pattern_assembly.h"
#include "kernels/spd_factorization.h"

namespace bdflat::ipm {

class KktSystem {
 public:
  // Pattern, dense-column detection, scatter maps and CHOLMOD analysis for `p`'s pattern.
  [[nodiscard]] ::bdflat::Status setup(const Problem& p,
                                       const ConeSet& K,
                                       const Settings& s,
                                       Timings& t);
  // Copies the values of P, A, G (same pattern as in setup) into the per-block storage.
  void load_values(const Problem& p);
  // Assembles H for scaling W and factors it (static + bounded dynamic regularization).
  // Returns kOk or the last failure status; `retries` counts refactorizations.
  [[nodiscard]] kernels::FactorStatus factor(const NtScaling& W, Timings& t, int32_t& retries);
  // Solves the KKT system above with at most max_refine (< 0: settings.refine_max_iter)
  // iterative refinement steps; returns the steps taken.
  int32_t solve(const Eigen::VectorXd& rx,
                const Eigen::VectorXd& ry,
                const Eigen::VectorXd& rz,
                Eigen::VectorXd& dx,
                Eigen::VectorXd& dy,
                Eigen::VectorXd& dz,
                Timings& t,
                int32_t max_refine = -1);

  [[nodiscard]] int32_t num_dense_columns() const noexcept {
    return static_cast<int32_t>(dense_.size());
  }
  [[nodiscard]] double factor_nonzeros() const { return chol_.factor_nonzeros(); }
  [[nodiscard]] int32_t num_analyses() const { return chol_.num_analyses(); }
  // Last solve's final relative residual ||K d - r||_inf / (1 + ||r||_inf).
  [[nodiscard]] double last_residual() const noexcept { return last_residual_; }

 private:
  struct Block {
    int32_t row0, rows, soc;  // G rows [row0, row0+rows); soc index or -1 (one orthant row)
    int64_t col0;             // into cols_ (sorted global columns touched by the rows)
    int32_t ncols;
    int64_t g0;  // into gloc_ (rows x ncols, column-major)
    int64_t c0;  // into contrib_ (ncols (ncols+1)/2 upper pairs)
  };
  int64_t target_of(int32_t ja, int32_t jc) const;  // ja <= jc global columns
  void split_variables(const Problem& p);           // dense-column detection
  void build_blocks(const Problem& p);
  void build_pattern(const Problem& p);
  void build_gather_map(const Problem& p);
  void assemble(const NtScaling& W);
  void solve_reduced(const Eigen::VectorXd& f,
                     const Eigen::VectorXd& g,
                     Eigen::VectorXd& dx,
                     Eigen::VectorXd& dy);
  void solve_once(const Eigen::VectorXd& rx,
                  const Eigen::VectorXd& ry,
                  const Eigen::VectorXd& rz,
                  Eigen::VectorXd& dx,
                  Eigen::VectorXd& dy,
                  Eigen::VectorXd& dz);
  void residual(const Eigen::VectorXd& rx,
                const Eigen::VectorXd& ry,
                const Eigen::VectorXd& rz,
                const Eigen::VectorXd& dx,
                const Eigen::VectorXd& dy,
                const Eigen::VectorXd& dz,
                Eigen::VectorXd& ex,
                Eigen::VectorXd& ey,
                Eigen::VectorXd& ez) const;

  Settings settings_;
  ConeSet K_;
  int32_t n_ = 0, m_ = 0, p_ = 0, ns_ = 0;
  std::vector<int32_t> dense_;         // global indices of dense columns (sorted)
  std::vector<int32_t> sparse_index_;  // global -> sparse index or -1
  std::vector<int32_t> dense_index_;   // global -> dense index or -1
  std::vector<int32_t> sparse_vars_;   // sparse index -> global
  std::vector<Block> blocks_;
  std::vector<int32_t> block_of_row_;
  std::vector<int32_t> cols_;
  std::vector<double> gloc_;
  std::vector<double> contrib_;  // block contributions, then P values
  int64_t num_block_contrib_ = 0;
  kernels::GatherMap gather_;
  std::vector<double> values_;  // [H_ss values | H_sd (ns x kd) | H_dd (kd x kd)]
  SparseMatrix H_;              // upper, ns x ns
  Eigen::MatrixXd B_, C_, Z_;   // border ns x k, corner k x k, Z = H_ss^{-1} B
  Eigen::FullPivLU<Eigen::MatrixXd> S_lu_;
  SparseMatrix P_full_, A_, G_;  // current values (P symmetric full)
  const NtScaling* W_ = nullptr;
  double delta_ = 0.0;
  double last_residual_ = 0.0;
  kernels::SpdFactorization chol_;
};

}  // namespace bdflat::ipm
