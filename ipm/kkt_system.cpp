// KktSystem numerics: per-block assembly of H = P + sum_b G_b' W_b^{-2} G_b (parallel,
// deterministic through the GatherMap), factorization with static + dynamic
// regularization, the bordered (dense-column / equality) Schur complement, and
// iterative refinement against the unregularized KKT residual. See kkt_system.h.
#include "ipm/kkt_system.h"

#include <algorithm>
#include <cmath>

#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {
namespace {

double inf_norm(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

}  // namespace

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
  B_.setZero(ns_, kb);
  C_.setZero(kb, kb);
  const double* hsd = values_.data() + H_.nonZeros();
  for (int32_t d = 0; d < kd; ++d)
    B_.col(d) = Eigen::Map<const Eigen::VectorXd>(
        hsd + static_cast<size_t>(d) * static_cast<size_t>(ns_), ns_);
  const double* hdd = hsd + static_cast<size_t>(ns_) * static_cast<size_t>(kd);
  for (int32_t a = 0; a < kd; ++a) {
    for (int32_t c = a; c < kd; ++c) C_(a, c) = C_(c, a) = hdd[a * kd + c];
  }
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
  const int32_t kd = num_dense_columns(), kb = kd + p_;
  for (int32_t d = 0; d < kd; ++d) max_diag = std::max(max_diag, C_(d, d));
  delta_ = settings_.static_reg + settings_.static_reg_proportional * max_diag;
  double beta = delta_;
  double dynamic = 0.0;
  while (ns_ > 0) {
    const kernels::FactorStatus fs = chol_.factorize(H_, beta);
    ++t.factorizations;
    if (fs == kernels::FactorStatus::kOk) break;
    if (fs != kernels::FactorStatus::kNotPositiveDefinite ||
        retries >= settings_.max_factor_retries)
      return fs;
    dynamic = dynamic == 0.0 ? settings_.dynamic_shift_initial * std::max(1.0, max_diag)
                             : dynamic * settings_.dynamic_shift_growth;
    beta = delta_ + dynamic;
    ++retries;
  }
  delta_ = beta;
  if (kb > 0) {
    for (int32_t d = 0; d < kd; ++d) C_(d, d) += delta_;
    for (int32_t r = 0; r < p_; ++r) C_(kd + r, kd + r) -= settings_.static_reg;
    if (ns_ > 0) {
      if (chol_.solve(B_, Z_) != kernels::FactorStatus::kOk) return kernels::FactorStatus::kFailed;
      C_.noalias() -= B_.transpose() * Z_;
    }
    S_lu_.compute(C_);
    if (!S_lu_.isInvertible()) return kernels::FactorStatus::kNotPositiveDefinite;
  }
  return kernels::FactorStatus::kOk;
}

void KktSystem::solve_reduced(const Eigen::VectorXd& f,
                              const Eigen::VectorXd& g,
                              Eigen::VectorXd& dx,
                              Eigen::VectorXd& dy) {
  const int32_t kd = num_dense_columns(), kb = kd + p_;
  Eigen::VectorXd fs(ns_), u;
  for (int32_t i = 0; i < ns_; ++i) fs[i] = f[sparse_vars_[static_cast<size_t>(i)]];
  if (ns_ > 0) {
    (void)chol_.solve(fs, u);
  } else {
    u.resize(0);
  }
  dx.resize(n_);
  dy.resize(p_);
  if (kb > 0) {
    Eigen::VectorXd r(kb);
    for (int32_t d = 0; d < kd; ++d) r[d] = f[dense_[static_cast<size_t>(d)]];
    r.tail(p_) = g;
    if (ns_ > 0) r.noalias() -= B_.transpose() * u;
    const Eigen::VectorXd w = S_lu_.solve(r);
    if (ns_ > 0) u.noalias() -= Z_ * w;
    for (int32_t d = 0; d < kd; ++d) dx[dense_[static_cast<size_t>(d)]] = w[d];
    dy = w.tail(p_);
  }
  for (int32_t i = 0; i < ns_; ++i) dx[sparse_vars_[static_cast<size_t>(i)]] = u[i];
}

// dz = W^{-2}(G dx - rz) with (P + G'W^{-2}G) dx + A'dy = rx + G'W^{-2} rz, A dx = ry.
void KktSystem::solve_once(const Eigen::VectorXd& rx,
                           const Eigen::VectorXd& ry,
                           const Eigen::VectorXd& rz,
                           Eigen::VectorXd& dx,
                           Eigen::VectorXd& dy,
                           Eigen::VectorXd& dz) {
  Eigen::VectorXd t1, f;
  W_->apply_winv2(K_, rz, t1);
  f = rx;
  f.noalias() += G_.transpose() * t1;
  solve_reduced(f, ry, dx, dy);
  t1 = G_ * dx - rz;
  W_->apply_winv2(K_, t1, dz);
}

void KktSystem::residual(const Eigen::VectorXd& rx,
                         const Eigen::VectorXd& ry,
                         const Eigen::VectorXd& rz,
                         const Eigen::VectorXd& dx,
                         const Eigen::VectorXd& dy,
                         const Eigen::VectorXd& dz,
                         Eigen::VectorXd& ex,
                         Eigen::VectorXd& ey,
                         Eigen::VectorXd& ez) const {
  ex = rx - P_full_ * dx - G_.transpose() * dz;
  if (p_ > 0) ex.noalias() -= A_.transpose() * dy;
  ey = ry - A_ * dx;
  Eigen::VectorXd w2;
  W_->apply_w2(K_, dz, w2);
  ez = rz - G_ * dx + w2;
}

int32_t KktSystem::solve(const Eigen::VectorXd& rx,
                         const Eigen::VectorXd& ry,
                         const Eigen::VectorXd& rz,
                         Eigen::VectorXd& dx,
                         Eigen::VectorXd& dy,
                         Eigen::VectorXd& dz,
                         Timings& t,
                         int32_t max_refine) {
  const int32_t max_steps = max_refine < 0 ? settings_.refine_max_iter : max_refine;
  kernels::ScopedTimer st(&t.solve_s);
  solve_once(rx, ry, rz, dx, dy, dz);
  Eigen::VectorXd ex, ey, ez, cx, cy, cz;
  residual(rx, ry, rz, dx, dy, dz, ex, ey, ez);
  const double rnorm = std::max({inf_norm(rx), inf_norm(ry), inf_norm(rz)});
  double err = std::max({inf_norm(ex), inf_norm(ey), inf_norm(ez)});
  int32_t steps = 0;
  while (steps < max_steps && err > settings_.refine_abstol + settings_.refine_reltol * rnorm) {
    solve_once(ex, ey, ez, cx, cy, cz);
    cx += dx;
    cy += dy;
    cz += dz;
    Eigen::VectorXd fx, fy, fz;
    residual(rx, ry, rz, cx, cy, cz, fx, fy, fz);
    const double e2 = std::max({inf_norm(fx), inf_norm(fy), inf_norm(fz)});
    ++steps;
    if (!(e2 < err)) break;  // no improvement: keep the previous solution
    dx.swap(cx);
    dy.swap(cy);
    dz.swap(cz);
    ex.swap(fx);
    ey.swap(fy);
    ez.swap(fz);
    const bool slow = e2 * settings_.refine_stop_ratio > err;
    err = e2;
    if (slow) break;
  }
  last_residual_ = err / (1.0 + rnorm);
  return steps;
}

}  // namespace bdflat::ipm
