// Ruiz equilibration; see equilibration.h. Each pass divides every column and row by
// the square root of its infinity norm (SOC blocks: the largest row norm in the block).
#include "ipm/equilibration.h"

#include <algorithm>
#include <cmath>

namespace bdflat::ipm {
namespace {

double inv_sqrt_clip(double norm, double lo, double hi) {
  if (!(norm > 0.0) || !std::isfinite(norm)) return 1.0;
  return std::clamp(1.0 / std::sqrt(norm), lo, hi);
}

// M <- diag(r) M diag(c) (r may be empty for the symmetric P case, then r = c).
void scale(SparseMatrix& M, const Eigen::VectorXd& r, const Eigen::VectorXd& c) {
  for (Eigen::Index j = 0; j < M.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(M, j); it; ++it) it.valueRef() *= r[it.row()] * c[j];
  }
}

void col_norms(const SparseMatrix& M, Eigen::VectorXd& cn) {
  for (Eigen::Index j = 0; j < M.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(M, j); it; ++it)
      cn[j] = std::max(cn[j], std::abs(it.value()));
  }
}

void row_norms(const SparseMatrix& M, Eigen::VectorXd& rn) {
  for (Eigen::Index j = 0; j < M.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(M, j); it; ++it)
      rn[it.row()] = std::max(rn[it.row()], std::abs(it.value()));
  }
}

}  // namespace

Equilibration equilibrate(
    const Problem& in, const ConeSet& K, int passes, double lo, double hi, Problem& out) {
  out = in;
  const Eigen::Index n = in.q.size(), m = in.G.rows(), p = in.A.rows();
  Equilibration eq{Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(m), Eigen::VectorXd::Ones(p),
                   1.0};
  Eigen::VectorXd d(n), e(m), f(p), cn(n), rn(m), an(p);
  for (int pass = 0; pass < passes; ++pass) {
    cn.setZero();
    rn.setZero();
    an.setZero();
    col_norms(out.G, cn);
    col_norms(out.A, cn);
    col_norms(out.P, cn);
    row_norms(out.P, cn);  // P is stored as its upper triangle: rows are columns too
    row_norms(out.G, rn);
    row_norms(out.A, an);
    for (int32_t k = 0; k < K.num_soc(); ++k) {  // uniform within each SOC block
      auto blk = rn.segment(K.soc_offset(k), K.soc_dim(k));
      blk.setConstant(blk.maxCoeff());
    }
    for (Eigen::Index j = 0; j < n; ++j) d[j] = inv_sqrt_clip(cn[j], lo, hi);
    for (Eigen::Index i = 0; i < m; ++i) e[i] = inv_sqrt_clip(rn[i], lo, hi);
    for (Eigen::Index i = 0; i < p; ++i) f[i] = inv_sqrt_clip(an[i], lo, hi);
    scale(out.G, e, d);
    scale(out.A, f, d);
    scale(out.P, d, d);
    eq.D.array() *= d.array();
    eq.E.array() *= e.array();
    eq.F.array() *= f.array();
  }
  out.q = eq.D.cwiseProduct(in.q);
  out.h = eq.E.cwiseProduct(in.h);
  out.b = eq.F.cwiseProduct(in.b);
  if (passes > 0) {
    // Objective scaling c = 1 / max(mean column norm of P~, ||q~||_inf), clipped.
    cn.setZero();
    col_norms(out.P, cn);
    row_norms(out.P, cn);
    const double pn = n > 0 ? cn.mean() : 0.0;
    const double qn = n > 0 ? out.q.lpNorm<Eigen::Infinity>() : 0.0;
    const double s = std::max(pn, qn);
    eq.c = s > 0.0 ? std::clamp(1.0 / s, lo, hi) : 1.0;
    out.q *= eq.c;
    out.P *= eq.c;
  }
  return eq;
}

}  // namespace bdflat::ipm
