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
// Quasidefinite variant (Settings::kkt_method, kkt_quasidefinite.cpp): long orthant rows that
// are multiples of each other on the sparse columns are grouped and each group's rank-one term of H
// stays as one unreduced row of a quasidefinite matrix factored by MUMPS LDL' without pivoting
// (same border). Invariant: values are refilled through a GatherMap computed once per pattern.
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
#include "kernels/quasidefinite_ldl.h"
#include "kernels/spd_factorization.h"
#include "kernels/supernodal_ldl.h"

namespace bdflat::ipm {

// One (x, y, z) triple: a KKT right-hand side or solution.
struct KktVectors {
  Eigen::VectorXd x, y, z;
};

class KktSystem {
 public:
  // Pattern, dense-column detection, scatter maps and CHOLMOD analysis for `p`'s pattern.
  [[nodiscard]] ::bdflat::Status setup(const Problem& p,
                                       const ConeSet& K,
                                       const Settings& s,
                                       Timings& t);
  // Copies the values of P, A, G (same pattern as in setup) into the per-block storage.
  // false: the values break the row grouping of the quasidefinite variant (set up again).
  [[nodiscard]] bool load_values(const Problem& p);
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
  // Several right-hand sides at once: each refinement round is one multi-column pass
  // through the factor for the columns not yet converged (same per-column rule as solve()).
  // rhs[k] -> sol[k]; max_refine[k] as above; returns the steps taken per column.
  std::vector<int32_t> solve_many(const std::vector<KktVectors>& rhs,
                                  std::vector<KktVectors>& sol,
                                  const std::vector<int32_t>& max_refine,
                                  Timings& t);
  // The refinement stopping test of the next solves: ||res|| <= abstol + reltol ||rhs||
  // (Settings::refine_tol_factor: the solver loosens it for loose stopping rules).
  void set_refine_tolerance(double reltol, double abstol) {
    refine_reltol_ = reltol;
    refine_abstol_ = abstol;
  }

  [[nodiscard]] int32_t num_dense_columns() const noexcept {
    return static_cast<int32_t>(dense_.size());
  }
  [[nodiscard]] double factor_nonzeros() const {
    if (!qd_) return chol_.factor_nonzeros();
    return own_ldl_ ? sldl_.factor_nonzeros() : ldl_.factor_nonzeros();
  }
  [[nodiscard]] int32_t num_analyses() const {
    if (!qd_) return chol_.num_analyses();
    return own_ldl_ ? sldl_.num_analyses() : ldl_.num_analyses();
  }
  // The method setup() resolved kAuto to.
  [[nodiscard]] KktMethod method() const noexcept {
    if (!qd_) return KktMethod::kNormalCholmod;
    return own_ldl_ ? KktMethod::kQuasidefiniteSupernodal : KktMethod::kQuasidefiniteMumps;
  }
  // G of the last load_values() in row-major order (parallel products).
  [[nodiscard]] const RowSparseMatrix& g_rows() const noexcept { return G_rows_; }
  // Unreduced rows (row groups) of the quasidefinite variant; 0 for the normal equations.
  [[nodiscard]] int32_t num_unreduced_rows() const noexcept { return nl_; }

 private:
  struct Block {
    int32_t row0, rows, soc;  // G rows [row0, row0+rows); soc index or -1 (one orthant row)
    int64_t col0;             // into cols_ (sorted global columns touched by the rows)
    int32_t ncols;
    int64_t g0;  // into gloc_ (rows x ncols, column-major)
    int64_t c0;  // into contrib_ (ncols (ncols+1)/2 upper pairs)
  };
  int64_t target_of(int32_t ja, int32_t jc) const;                // ja <= jc global columns
  void split_variables(const Problem& p);                         // dense-column detection
  [[nodiscard]] ::bdflat::Status build_blocks(const Problem& p);  // refuses too large blocks
  void build_pattern(const Problem& p);
  void build_gather_map(const Problem& p);
  bool choose_quasidefinite() const;  // resolves settings_.kkt_method
  void build_row_groups();            // slots / groups of unreduced rows
  void clear_row_groups();            // no unreduced rows (normal equations)
  static double multiple_of(const double* v, const double* a, int32_t k);
  void build_quasidefinite_pattern();                // S_ from H_ and the groups' a_g
  bool load_quasidefinite_values(const Problem& p);  // a_g into S_; false: grouping broken
  void assemble_row_groups(const NtScaling& W);      // omega_, border rows, corner term
  void group_rhs(const Eigen::VectorXd& rz, double* rho, double* fx) const;
  void group_dz(const Eigen::VectorXd& rz,
                const double* zeta,
                const Eigen::VectorXd& dx,
                Eigen::VectorXd& dz) const;
  kernels::FactorStatus factor_border(const Eigen::MatrixXd& C0, double beta, Timings& t);
  // The border goes through forward / backward half solves of our LDL' (sldl_).
  [[nodiscard]] bool half_border() const noexcept { return qd_ && own_ldl_; }
  kernels::FactorStatus factor_sparse(double beta);  // H_ (CHOLMOD) or S_ (MUMPS)
  kernels::FactorStatus sparse_solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X);
  kernels::FactorStatus sparse_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  void assemble(const NtScaling& W);
  // Columns of F = [x part (n); group rows (nl_)], G = equality parts -> dx, dy, ζ.
  void solve_reduced(const Eigen::MatrixXd& F,
                     const Eigen::MatrixXd& G,
                     Eigen::MatrixXd& DX,
                     Eigen::MatrixXd& DY,
                     Eigen::MatrixXd& Zg);
  // One unrefined solve of every column of r (one pass through the factor).
  // One unrefined solve of every column of r; gdx = G [d.x ...] (reused by residual()).
  void solve_once(const std::vector<const KktVectors*>& r,
                  std::vector<KktVectors>& d,
                  Eigen::MatrixXd& gdx);
  void residual(const KktVectors& r,
                const KktVectors& d,
                const Eigen::Ref<const Eigen::VectorXd>& gdx,
                KktVectors& e) const;

  Settings settings_;
  double refine_reltol_ = 0, refine_abstol_ = 0;  // setup(): the Settings'; set_refine_tolerance
  ConeSet K_;
  int32_t n_ = 0, m_ = 0, p_ = 0, ns_ = 0;
  bool qd_ = false;                    // quasidefinite variant
  bool own_ldl_ = false;               // ... factored by sldl_ (else MUMPS, ldl_)
  int32_t nl_ = 0;                     // row groups = unreduced rows of S_ (qd_ only)
  int32_t nr_ = 0;                     // rows of the sparse factor: ns_ + nl_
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
  std::vector<double> values_;        // [H_ss values | H_sd (ns x kd) | H_dd (kd x kd)]
  SparseMatrix H_;                    // upper, ns x ns
  SparseMatrix S_;                    // upper, nr x nr: H_ columns, then one column per group
  std::vector<int32_t> slot_of_row_;  // G row -> slot (grouped orthant rows) or -1
  std::vector<int32_t> slot_row_;     // slot -> G row; slots of group g: [group_ptr_[g], [g+1])
  std::vector<double> slot_alpha_;    // α_r: row r's sparse part is α_r a_g (first row: 1)
  std::vector<int32_t> group_ptr_;
  Eigen::MatrixXd dense_coef_;   // slot x dense column: v_r = G(r, dense d) / α_r
  std::vector<double> omega_;    // per group: sum of W_r^{-2} over its rows
  std::vector<double> slot_mu_;  // per slot: μ_r = α_r² W_r^{-2} of the last factor()
  Eigen::MatrixXd B_, C_, Z_;    // border nr x k, corner k x k, Z = H_ss^{-1} B, or
                                 // L^{-1}P B with half_border()
  Eigen::MatrixXd Vd_;           // half_border(): D^{-1} L^{-1}P B
  Eigen::FullPivLU<Eigen::MatrixXd> S_lu_;
  SparseMatrix P_full_, A_, G_;  // current values (P symmetric full)
  RowSparseMatrix G_rows_;       // G_ row-major: G x in parallel
  const NtScaling* W_ = nullptr;
  double delta_ = 0.0;
  int64_t num_solves_ = 0;  // right-hand sides through sparse_solve()
  kernels::SpdFactorization chol_;
  kernels::QuasidefiniteLdl ldl_;
  kernels::SupernodalLdl sldl_;
};

}  // namespace bdflat::ipm
