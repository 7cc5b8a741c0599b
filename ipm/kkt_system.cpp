// KktSystem numerics: per-block assembly of H = P + sum_b G_b' W_b^{-2} G_b (parallel,
// deterministic through the GatherMap), factorization with static + dynamic
// regularization, the bordered (dense-column / equality) Schur complement, and
// solves: kkt_solve.cpp. See kkt_system.h.
#include "ipm/kkt_system.h"

#include <algorithm>
#include <cmath>

#include "ipm/tall_skinny.h"
#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {

// Block contribution G_b' W_b^{-2} G_b = (W_b^{-1} G_b)'(W_b^{-1} G_b), upper pairs (a <= c).
void KktSystem::assemble(const NtScaling& W) {
  kernels::parallel_for(static_cast<int64_t>(blocks_.size()), [&](int64_t bi) {
    const Block& B = blocks_[static_cast<size_t>(bi)];
    const double* g = gloc_.data() + B.g0;
    double* out = contrib_.data() + B.c0;
    if (B.soc < 0) {
      const double wt = 1.0 / (W.w[B.row0] * W.w[B.row0]);  // W^{-2} = z/s
      for (int32_t c = 0; c < B.ncols; ++c) {
        for (int32_t a = 0; a <= c; ++a) out[c * (c + 1) / 2 + a] = wt * g[a] * g[c];
      }
      return;
    }
    thread_local std::vector<double> V;
    V.assign(g, g + static_cast<int64_t>(B.rows) * B.ncols);
    W.soc_winv_block(K_, B.soc, V.data(), B.ncols);
    for (int32_t c = 0; c < B.ncols; ++c) {
      const double* vc = V.data() + static_cast<size_t>(c) * static_cast<size_t>(B.rows);
      for (int32_t a = 0; a <= c; ++a) {
        const double* va = V.data() + static_cast<size_t>(a) * static_cast<size_t>(B.rows);
        double d = 0.0;
        for (int32_t r = 0; r < B.rows; ++r) d += va[r] * vc[r];
        out[c * (c + 1) / 2 + a] = d;
      }
    }
  });
  gather_.gather(contrib_.data(), values_.data());
  std::copy(values_.begin(), values_.begin() + H_.nonZeros(), H_.valuePtr());
  // Border B = [H_sd, A_s'] and corner C = [[H_dd, A_d'], [A_d, 0]] (regularized in factor()).
  const int32_t kd = num_dense_columns(), kb = kd + p_;
  B_.setZero(nr_, kb);
  C_.setZero(kb, kb);
  const double* hsd = values_.data() + H_.nonZeros();
  // Rows ns_.. of the border (reduced row groups, qd_) are set by assemble_row_groups().
  for (int32_t d = 0; d < kd; ++d)
    B_.col(d).head(ns_) = Eigen::Map<const Eigen::VectorXd>(
        hsd + static_cast<size_t>(d) * static_cast<size_t>(ns_), ns_);
  const double* hdd = hsd + static_cast<size_t>(ns_) * static_cast<size_t>(kd);
  for (int32_t a = 0; a < kd; ++a) {
    for (int32_t c = a; c < kd; ++c) C_(a, c) = C_(c, a) = hdd[a * kd + c];
  }
  if (qd_) assemble_row_groups(W);  // group rows of the border, corner correction
  for (int32_t j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(A_, j); it; ++it) {
      const auto r = static_cast<int32_t>(it.row());
      const int32_t sj = sparse_index_[static_cast<size_t>(j)];
      if (sj >= 0) {
        B_(sj, kd + r) = it.value();
      } else {
        const int32_t dj = dense_index_[static_cast<size_t>(j)];
        C_(kd + r, dj) = C_(dj, kd + r) = it.value();
      }
    }
  }
}

// Schur complement of the border (dense columns, then equality rows) after the sparse
// factor with shift beta: S = C - B' H^{-1} B, C with +beta on the dense-column diagonal
// and -static_reg on the equality diagonal. With our LDL' (half_border()) only the forward
// half of the border's solve is needed: B' H^{-1} B = (L^{-1}PB)' D^{-1} (L^{-1}PB).
kernels::FactorStatus KktSystem::factor_border(const Eigen::MatrixXd& C0, double beta, Timings& t) {
  const int32_t kd = num_dense_columns(), kb = kd + p_;
  if (kb == 0) return kernels::FactorStatus::kOk;
  C_ = C0;
  for (int32_t d = 0; d < kd; ++d) C_(d, d) += beta;
  for (int32_t r = 0; r < p_; ++r) C_(kd + r, kd + r) -= settings_.static_reg;
  if (nr_ > 0) t.sparse_solves += B_.cols();
  if (nr_ > 0 && half_border()) {  // Z = L^{-1}P B, Vd = D^{-1} Z: B'H^{-1}B = Z' Vd
    if (sldl_.solve_lower(B_, Z_) != kernels::FactorStatus::kOk) {
      return kernels::FactorStatus::kFailed;
    }
    Vd_ = Z_;
    sldl_.apply_inverse_pivots(Vd_);
    subtract_at_b(Z_, Vd_, C_);
  } else if (nr_ > 0) {
    if (sparse_solve(B_, Z_) != kernels::FactorStatus::kOk) return kernels::FactorStatus::kFailed;
    subtract_at_b(B_, Z_, C_);
  }
  S_lu_.compute(C_);
  if (!S_lu_.isInvertible() || !C_.allFinite()) return kernels::FactorStatus::kNotPositiveDefinite;
  return kernels::FactorStatus::kOk;
}

kernels::FactorStatus KktSystem::factor(const NtScaling& W, Timings& t, int32_t& retries) {
  W_ = &W;
  retries = 0;
  {
    kernels::ScopedTimer st(&t.assembly_s);
    assemble(W);
  }
  kernels::ScopedTimer st(&t.factor_s);
  double max_diag = 0.0;
  for (int32_t j = 0; j < ns_; ++j) {
    max_diag =
        std::max(max_diag, H_.valuePtr()[H_.outerIndexPtr()[j + 1] - 1]);  // diagonal is last
  }
  const int32_t kd = num_dense_columns();
  for (int32_t d = 0; d < kd; ++d) max_diag = std::max(max_diag, C_(d, d));
  delta_ = settings_.static_reg + settings_.static_reg_proportional * max_diag;
  double beta = delta_;
  double dynamic = 0.0;
  // Shift-and-retry covers both the sparse factor (CHOLMOD not positive definite at
  // L->minor) and the small Schur complement of the dense columns / equality border,
  // which can lose definiteness in the last iterations even when the sparse part factors.
  const Eigen::MatrixXd C0 = C_;
  for (;;) {
    kernels::FactorStatus fs = kernels::FactorStatus::kOk;
    if (nr_ > 0) {
      fs = factor_sparse(beta);
      ++t.factorizations;
    }
    if (fs == kernels::FactorStatus::kOk) fs = factor_border(C0, beta, t);
    if (fs == kernels::FactorStatus::kOk) break;
    if (fs != kernels::FactorStatus::kNotPositiveDefinite ||
        retries >= settings_.max_factor_retries) {
      return fs;
    }
    dynamic = dynamic == 0.0 ? settings_.dynamic_shift_initial * std::max(1.0, max_diag)
                             : dynamic * settings_.dynamic_shift_growth;
    beta = delta_ + dynamic;
    ++retries;
  }
  delta_ = beta;
  return kernels::FactorStatus::kOk;
}

}  // namespace bdflat::ipm
