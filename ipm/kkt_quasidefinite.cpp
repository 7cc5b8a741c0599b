// KktSystem, quasidefinite variant: the orthant rows l = [0, nl_) of G are kept unreduced,
//   S = [[H0, G_l'], [G_l, -(W_l^2 + delta_s I)]],  H0 = P + G_q'W_q^{-2}G_q + beta I,
// which is quasidefinite (H0 > 0, -(W_l^2 + delta_s) < 0), so an LDL' in any symmetric
// order exists with exactly nl_ negative pivots [Vanderbei 1995]; MUMPS factors it with the
// static PORD order (kernels/quasidefinite_ldl.h). Long orthant rows (curvature rows,
// ~12 nnz) fill H = G'W^{-2}G with 12x12 blocks; unreduced they cost ~7x fewer flops
// (notes/socp-solvers.md §6). Invariant: S_'s first H_.nonZeros() values are H_'s.
#include <algorithm>

#include "ipm/kkt_system.h"

namespace bdflat::ipm {

// kAuto: the normal equations. Measured at 100K triangles on the V1-shaped synthetic problem
// (2 inf-norm rows per vertex, identical patterns): MUMPS LDL' of S has nnz(L) 2.2e7 vs
// CHOLMOD's 2.6e7 for H, but its factorization and solves are ~1.7x slower here.
bool KktSystem::choose_quasidefinite(const Problem& /*p*/) const {
  switch (settings_.kkt_method) {
    case KktMethod::kNormalCholmod:
      return false;
    case KktMethod::kQuasidefiniteMumps:
      return true;
    case KktMethod::kAuto:
      return false;
  }
  return false;
}

// S_ columns [0, ns_) are H_'s; column ns_ + i holds G(i, sparse j) at row sparse(j), then
// the diagonal. gl_pos_ maps each stored entry of G to its S_ value (or -1).
void KktSystem::build_quasidefinite_pattern(const Problem& p) {
  std::vector<std::vector<int32_t>> rows(static_cast<size_t>(nl_));
  for (int32_t j = 0; j < n_; ++j) {
    const int32_t sj = sparse_index_[static_cast<size_t>(j)];
    if (sj < 0) continue;
    for (SparseMatrix::InnerIterator it(p.G, j); it; ++it) {
      if (it.row() < nl_) rows[static_cast<size_t>(it.row())].push_back(sj);  // sj ascending
    }
  }
  const int64_t nh = H_.nonZeros();
  int64_t nnz = nh;
  for (const auto& r : rows) nnz += static_cast<int64_t>(r.size()) + 1;
  S_ = SparseMatrix(nr_, nr_);
  S_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  std::copy(H_.outerIndexPtr(), H_.outerIndexPtr() + ns_ + 1, S_.outerIndexPtr());
  std::copy(H_.innerIndexPtr(), H_.innerIndexPtr() + nh, S_.innerIndexPtr());
  int64_t q = nh;
  for (int32_t i = 0; i < nl_; ++i) {
    for (int32_t r : rows[static_cast<size_t>(i)]) S_.innerIndexPtr()[q++] = r;
    S_.innerIndexPtr()[q++] = ns_ + i;
    S_.outerIndexPtr()[ns_ + i + 1] = static_cast<int32_t>(q);
  }
  std::fill(S_.valuePtr(), S_.valuePtr() + nnz, 0.0);
  gl_pos_.assign(static_cast<size_t>(p.G.nonZeros()), -1);
  for (int32_t j = 0; j < n_; ++j) {
    const int32_t sj = sparse_index_[static_cast<size_t>(j)];
    if (sj < 0) continue;
    for (int32_t e = p.G.outerIndexPtr()[j]; e < p.G.outerIndexPtr()[j + 1]; ++e) {
      const int32_t i = p.G.innerIndexPtr()[e];
      if (i < nl_) gl_pos_[static_cast<size_t>(e)] = kernels::value_position(S_, sj, ns_ + i);
    }
  }
}

void KktSystem::load_quasidefinite_values(const Problem& p) {
  for (size_t e = 0; e < gl_pos_.size(); ++e) {
    if (gl_pos_[e] >= 0) S_.valuePtr()[gl_pos_[e]] = p.G.valuePtr()[e];
  }
}

kernels::FactorStatus KktSystem::factor_sparse(double beta) {
  if (!qd_) return chol_.factorize(H_, beta);
  double* v = S_.valuePtr();
  std::copy(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), v);
  const int32_t* outer = S_.outerIndexPtr();
  for (int32_t j = 0; j < ns_; ++j) v[outer[j + 1] - 1] += beta;  // diagonal is last
  for (int32_t i = 0; i < nl_; ++i) {
    const double w = W_->w[i];
    v[outer[ns_ + i + 1] - 1] = -(w * w + settings_.static_reg);
  }
  return ldl_.factorize(S_, nl_);
}

kernels::FactorStatus KktSystem::sparse_solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) {
  num_solves_ += B.cols();
  return qd_ ? ldl_.solve(B, X) : chol_.solve(B, X);
}

kernels::FactorStatus KktSystem::sparse_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  ++num_solves_;
  return qd_ ? ldl_.solve(b, x) : chol_.solve(b, x);
}

}  // namespace bdflat::ipm
