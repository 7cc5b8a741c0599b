// KktSystem solves: the bordered sparse solve (dense columns / equality rows through the
// Schur complement of factor()), one unrefined KKT solve for a batch of right-hand sides
// (one multi-column pass through the sparse factor), and iterative refinement against the
// unregularized KKT residual, batched over the columns still above tolerance.
#include <algorithm>
#include <cmath>
#include <limits>

#include "ipm/kkt_system.h"
#include "ipm/sparse_products.h"
#include "ipm/tall_skinny.h"
#include "ipm/vector_ops.h"
#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {
namespace {

double max_norm(const KktVectors& v) {
  return std::max({inf_norm(v.x), inf_norm(v.y), inf_norm(v.z)});
}

}  // namespace

// [H_ss B; B' C] [u; w] = [f_s; (f_d, g)] with S = C - B'Z, Z = H_ss^{-1} B (factor()), or
// with our LDL' Z = L^{-1}P B and only forward + backward passes of f_s (factor_border()).
void KktSystem::solve_reduced(const Eigen::MatrixXd& F,
                              const Eigen::MatrixXd& G,
                              Eigen::MatrixXd& DX,
                              Eigen::MatrixXd& DY,
                              Eigen::MatrixXd& Zg) {
  const int32_t kd = num_dense_columns(), kb = kd + p_;
  const auto k = F.cols();
  Eigen::MatrixXd Fs(nr_, k), U, Y;
  kernels::parallel_for(
      ns_, [&](int64_t i) { Fs.row(i) = F.row(sparse_vars_[static_cast<size_t>(i)]); });
  Fs.bottomRows(nl_) = F.bottomRows(nl_);
  // Half solves (our LDL'): Y = L^{-1}P Fs, B'H^{-1}Fs = Vd'Y, U = P'L^{-T}D^{-1}(Y - Z W).
  const bool half = nr_ > 0 && kb > 0 && half_border();
  if (half) {
    num_solves_ += k;
    (void)sldl_.solve_lower(Fs, Y);
  } else if (nr_ > 0) {
    (void)sparse_solve(Fs, U);
  } else {
    U.resize(0, k);
  }
  DX.resize(n_, k);
  DY.resize(p_, k);
  if (kb > 0) {
    Eigen::MatrixXd R(kb, k);
    for (int32_t d = 0; d < kd; ++d) R.row(d) = F.row(dense_[static_cast<size_t>(d)]);
    R.bottomRows(p_) = G;
    if (half) {
      subtract_at_b(Vd_, Y, R);
    } else if (nr_ > 0) {
      subtract_at_b(B_, U, R);
    }
    const Eigen::MatrixXd Wm = S_lu_.solve(R);
    if (half) {
      subtract_a_w(Z_, Wm, Y);
      (void)sldl_.solve_upper(Y, U);
    } else if (nr_ > 0) {
      subtract_a_w(Z_, Wm, U);
    }
    for (int32_t d = 0; d < kd; ++d) DX.row(dense_[static_cast<size_t>(d)]) = Wm.row(d);
    DY = Wm.bottomRows(p_);
  }
  kernels::parallel_for(
      ns_, [&](int64_t i) { DX.row(sparse_vars_[static_cast<size_t>(i)]) = U.row(i); });
  Zg = U.bottomRows(nl_);
}

// dz = W^{-2}(G dx - rz) with (P + G'W^{-2}G) dx + A'dy = rx + G'W^{-2} rz, A dx = ry.
// Quasidefinite variant: the grouped rows' rz and dz go through the group unknowns
// (group_rhs / group_dz in kkt_quasidefinite.cpp).
void KktSystem::solve_once(const std::vector<const KktVectors*>& r,
                           std::vector<KktVectors>& d,
                           Eigen::MatrixXd& gdx) {
  const auto k = static_cast<Eigen::Index>(r.size());
  // G' T and G DX as one product each; G DX is returned for the refinement residual.
  Eigen::MatrixXd F(n_ + nl_, k), Gm(p_, k), DX, DY, Zg, &T = gdx;
  T.resize(m_, k);
  for (Eigen::Index c = 0; c < k; ++c) {
    W_->apply_winv2(K_, W2Operands{r[static_cast<size_t>(c)]->z.data(), nullptr, nullptr, nullptr,
                                   T.col(c).data()});
    for (int32_t q : slot_row_) T(q, c) = 0.0;
    F.col(c).head(n_) = r[static_cast<size_t>(c)]->x;
    Gm.col(c) = r[static_cast<size_t>(c)]->y;
  }
  add_transpose_product(G_, T.data(), T.rows(), k, F.data(), F.rows());
  for (Eigen::Index c = 0; c < k; ++c) {
    if (nl_ > 0) group_rhs(r[static_cast<size_t>(c)]->z, F.col(c).data() + n_, F.col(c).data());
  }
  solve_reduced(F, Gm, DX, DY, Zg);
  multiply(G_rows_, DX, T);
  d.resize(r.size());
  for (Eigen::Index c = 0; c < k; ++c) {
    KktVectors& o = d[static_cast<size_t>(c)];
    o.x = DX.col(c);
    o.y = DY.col(c);
    o.z.resize(m_);
    W_->apply_winv2(K_, W2Operands{T.col(c).data(), r[static_cast<size_t>(c)]->z.data(), nullptr,
                                   nullptr, o.z.data()});
    if (nl_ > 0) group_dz(r[static_cast<size_t>(c)]->z, Zg.col(c).data(), o.x, o.z);
  }
}

// e = r - K d, given gdx = G d.x (solve_once's product; a refined d = d0 + c has G d0.x + G c.x).
void KktSystem::residual(const KktVectors& r,
                         const KktVectors& d,
                         const Eigen::Ref<const Eigen::VectorXd>& gdx,
                         KktVectors& e) const {
  Eigen::VectorXd gz;
  transpose_multiply(G_, d.z, gz);
  e.x = r.x - P_full_ * d.x - gz;
  if (p_ > 0) e.x.noalias() -= A_.transpose() * d.y;
  e.y = r.y - A_ * d.x;
  e.z.resize(m_);  // (r.z - gdx) + W^2 d.z in one pass
  W_->apply_w2(K_, W2Operands{d.z.data(), nullptr, r.z.data(), gdx.data(), e.z.data()});
}

std::vector<int32_t> KktSystem::solve_many(const std::vector<KktVectors>& rhs,
                                           std::vector<KktVectors>& sol,
                                           const std::vector<int32_t>& max_refine,
                                           Timings& t) {
  kernels::ScopedTimer st(&t.solve_s);
  const int64_t solves0 = num_solves_;
  const size_t k = rhs.size();
  std::vector<const KktVectors*> ptr(k);
  for (size_t c = 0; c < k; ++c) ptr[c] = &rhs[c];
  Eigen::MatrixXd gs, gc;  // G sol.x and G corr.x, one column per right-hand side
  solve_once(ptr, sol, gs);
  std::vector<KktVectors> err_v(k);
  std::vector<double> rnorm(k), err(k);
  std::vector<int32_t> steps(k, 0), limit(k);
  std::vector<bool> active(k, true);
  for (size_t c = 0; c < k; ++c) {
    limit[c] = max_refine[c] < 0 ? settings_.refine_max_iter : max_refine[c];
    rnorm[c] = max_norm(rhs[c]);
    if (limit[c] == 0) {  // no refinement allowed: the residual is not needed
      active[c] = false;
      err[c] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    residual(rhs[c], sol[c], gs.col(static_cast<Eigen::Index>(c)), err_v[c]);
    err[c] = max_norm(err_v[c]);
  }
  for (;;) {
    std::vector<size_t> cols;
    std::vector<const KktVectors*> er;
    for (size_t c = 0; c < k; ++c) {
      if (active[c] && steps[c] < limit[c] && err[c] > refine_abstol_ + refine_reltol_ * rnorm[c]) {
        cols.push_back(c);
        er.push_back(&err_v[c]);
      } else {
        active[c] = false;
      }
    }
    if (cols.empty()) break;
    std::vector<KktVectors> corr;
    solve_once(er, corr, gc);
    for (size_t q = 0; q < cols.size(); ++q) {
      const size_t c = cols[q];
      KktVectors& cv = corr[q];
      add_scaled(1.0, sol[c].x, cv.x);
      cv.y += sol[c].y;
      add_scaled(1.0, sol[c].z, cv.z);
      const auto col = static_cast<Eigen::Index>(c);
      Eigen::VectorXd gcv = gc.col(static_cast<Eigen::Index>(q)) + gs.col(col);
      KktVectors f;
      residual(rhs[c], cv, gcv, f);
      const double e2 = max_norm(f);
      ++steps[c];
      if (!(e2 < err[c])) {  // no improvement: keep the previous solution
        active[c] = false;
        continue;
      }
      std::swap(sol[c], cv);
      std::swap(err_v[c], f);
      gs.col(col) = gcv;
      active[c] = !(e2 * settings_.refine_stop_ratio > err[c]);  // slow: stop
      err[c] = e2;
    }
  }
  t.sparse_solves += num_solves_ - solves0;
  return steps;
}

int32_t KktSystem::solve(const Eigen::VectorXd& rx,
                         const Eigen::VectorXd& ry,
                         const Eigen::VectorXd& rz,
                         Eigen::VectorXd& dx,
                         Eigen::VectorXd& dy,
                         Eigen::VectorXd& dz,
                         Timings& t,
                         int32_t max_refine) {
  std::vector<KktVectors> sol;
  const std::vector<int32_t> steps = solve_many({KktVectors{rx, ry, rz}}, sol, {max_refine}, t);
  dx = std::move(sol[0].x);
  dy = std::move(sol[0].y);
  dz = std::move(sol[0].z);
  return steps[0];
}

}  // namespace bdflat::ipm
