// KktSystem, quasidefinite variant: long orthant rows are not reduced into the normal matrix.
// Orthant rows whose sparse parts are multiples of one vector (g_r,s = α_r a_g; the ± pair of
// an ∞-norm row |J_v·dx - c| <= u [CLW16 §7.2]) form a group g. The group's term of
// H = G'W^{-2}G is rank one on the sparse variables, a_g ω_g a_g' with ω_g = Σ_r μ_r,
// μ_r = α_r² W_r^{-2}, so one extra row per group represents it exactly:
//   S = [[H0,  A',             H0_sd],      A = rows a_g',  Ω = diag(ω_g),
//        [A,  -(Ω^{-1} + δ),   Ĉ    ],      ĉ_g = Σ_r μ_r v_r / ω_g,  v_r = c_r / α_r,
//        [.    .               C_dd ]]      c_r = row r on the dense columns,
//   C_dd = H0_dd + Σ_g (1/ω_g) Σ_{r<q in g} μ_r μ_q (v_r - v_q)(v_r - v_q)'
// (the Lagrange form of Σ W_r^{-2} c_r c_r' - ω_g ĉ_g ĉ_g', free of cancellation). Its
// unknowns are ζ_g = Σ_r α_r dz_r; right-hand sides and the grouped rows' dz are mapped
// through the group (group_rhs, group_dz) so that no W_r^{-2} multiplies a difference of
// nearly equal terms. S is quasidefinite (H0 > 0, -(Ω^{-1} + δ) < 0): an LDL' in any symmetric
// order exists with one negative pivot per group [Vanderbei 1995]; MUMPS factors it in our
// METIS order (kernels/quasidefinite_ldl.h). A 12-entry curvature row costs a 12x12 dense
// block in H but 13 entries here (docs/design.md §5.2).
// Invariant: S_'s first H_.nonZeros() values are H_'s.
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "ipm/kkt_system.h"
#include "kernels/parallel_for.h"

namespace bdflat::ipm {
namespace {

using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;
constexpr double kGroupTol = 1e-13;  // relative mismatch accepted in a row group (refinement
                                     // against the true G removes its effect)

}  // namespace

// kAuto: the quasidefinite path (our supernodal LDL') when there are row groups and >=
// quasidefinite_min_size sparse variables (default 5000). It is faster from 1K triangles up
// (0.061 vs 0.123 s at 1K, 1.52 vs 3.68 s at 10K), but on small SCP subproblems (V5 on the
// test disk) its IPM stalls where the normal equations converge: kept for large sizes only.
bool KktSystem::choose_quasidefinite() const {
  switch (settings_.kkt_method) {
    case KktMethod::kNormalCholmod:
      return false;
    case KktMethod::kQuasidefiniteMumps:
    case KktMethod::kQuasidefiniteSupernodal:
      return true;
    case KktMethod::kAuto:
      return nl_ > 0 && ns_ >= settings_.quasidefinite_min_size;
  }
  return false;
}

// Groups of orthant rows with at least unreduced_row_min_nnz stored sparse entries whose
// sparse parts are multiples of each other (up to kGroupTol, relative: equilibration rounds
// each entry separately), numbered by their first row; slots list the rows group by group.
void KktSystem::build_row_groups() {
  slot_of_row_.assign(static_cast<size_t>(m_), -1);
  clear_row_groups();
  if (settings_.kkt_method == KktMethod::kNormalCholmod) return;
  const auto& Gr = G_rows_;  // setup() has set it from p.G
  std::map<std::vector<int32_t>, std::vector<int32_t>> groups_of_pattern;
  std::vector<std::vector<int32_t>> members;  // rows per group; members[g][0] defines a_g
  std::vector<int32_t> cols;
  std::vector<double> vals, first_vals;
  auto sparse_part = [&](int32_t i, std::vector<int32_t>& c, std::vector<double>& v) {
    c.clear();
    v.clear();
    for (RowMajor::InnerIterator it(Gr, i); it; ++it) {
      if (sparse_index_[static_cast<size_t>(it.col())] >= 0) {
        c.push_back(static_cast<int32_t>(it.col()));
        v.push_back(it.value());
      }
    }
  };
  std::vector<int32_t> first_cols;
  for (int32_t i = 0; i < K_.nonneg(); ++i) {
    sparse_part(i, cols, vals);
    if (static_cast<int32_t>(cols.size()) < settings_.unreduced_row_min_nnz) continue;
    std::vector<int32_t>& candidates = groups_of_pattern[cols];
    int32_t found = -1;
    for (int32_t g : candidates) {
      sparse_part(members[static_cast<size_t>(g)][0], first_cols, first_vals);
      if (multiple_of(vals.data(), first_vals.data(), static_cast<int32_t>(vals.size()))) {
        found = g;
        break;
      }
    }
    if (found < 0) {
      found = static_cast<int32_t>(members.size());
      candidates.push_back(found);
      members.emplace_back();
    }
    members[static_cast<size_t>(found)].push_back(i);
  }
  for (const auto& g : members) {
    for (int32_t r : g) {
      slot_of_row_[static_cast<size_t>(r)] = static_cast<int32_t>(slot_row_.size());
      slot_row_.push_back(r);
    }
    group_ptr_.push_back(static_cast<int32_t>(slot_row_.size()));
  }
  slot_alpha_.assign(slot_row_.size(), 1.0);
  nl_ = static_cast<int32_t>(members.size());
}

// α with |v_k - α a_k| <= kGroupTol max|v| for all k (α from a's largest entry); 0 if none.
double KktSystem::multiple_of(const double* v, const double* a, int32_t k) {
  int32_t jmax = 0;
  double vmax = 0.0;
  for (int32_t j = 0; j < k; ++j) {
    if (std::abs(a[j]) > std::abs(a[jmax])) jmax = j;
    vmax = std::max(vmax, std::abs(v[j]));
  }
  if (a[jmax] == 0.0 || v[jmax] == 0.0) return 0.0;
  const double alpha = v[jmax] / a[jmax];
  for (int32_t j = 0; j < k; ++j) {
    if (std::abs(v[j] - alpha * a[j]) > kGroupTol * vmax) return 0.0;
  }
  return alpha;
}

void KktSystem::clear_row_groups() {
  std::fill(slot_of_row_.begin(), slot_of_row_.end(), -1);
  slot_row_.clear();
  slot_alpha_.clear();
  group_ptr_.assign(1, 0);
  nl_ = 0;
}

// S_ columns [0, ns_) are H_'s; column ns_ + g holds a_g at rows sparse(j) (the first row's
// sparse entries in column order), then the diagonal.
void KktSystem::build_quasidefinite_pattern() {
  const auto& Gr = G_rows_;
  const int64_t nh = H_.nonZeros();
  int64_t nnz = nh;
  for (int32_t g = 0; g < nl_; ++g) {
    const int32_t r = slot_row_[static_cast<size_t>(group_ptr_[static_cast<size_t>(g)])];
    for (RowMajor::InnerIterator it(Gr, r); it; ++it)
      nnz += sparse_index_[static_cast<size_t>(it.col())] >= 0 ? 1 : 0;
    ++nnz;
  }
  S_ = SparseMatrix(nr_, nr_);
  S_.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  std::copy(H_.outerIndexPtr(), H_.outerIndexPtr() + ns_ + 1, S_.outerIndexPtr());
  std::copy(H_.innerIndexPtr(), H_.innerIndexPtr() + nh, S_.innerIndexPtr());
  int64_t q = nh;
  for (int32_t g = 0; g < nl_; ++g) {
    const int32_t r = slot_row_[static_cast<size_t>(group_ptr_[static_cast<size_t>(g)])];
    for (RowMajor::InnerIterator it(Gr, r); it; ++it) {  // columns ascending
      const int32_t sj = sparse_index_[static_cast<size_t>(it.col())];
      if (sj >= 0) S_.innerIndexPtr()[q++] = sj;
    }
    S_.innerIndexPtr()[q++] = ns_ + g;
    S_.outerIndexPtr()[ns_ + g + 1] = static_cast<int32_t>(q);
  }
  std::fill(S_.valuePtr(), S_.valuePtr() + nnz, 0.0);
}

// a_g from each group's first row, α_r of the others (kGroupTol); false if a row is no longer
// a multiple of its a_g (new values broke the grouping: the caller sets up again). The dense
// parts go to dense_coef_ as v_r = c_r / α_r.
bool KktSystem::load_quasidefinite_values(const Problem& p) {
  const auto& Gr = G_rows_;  // load_values() has set it from p.G
  std::vector<double> a, v;
  for (int32_t g = 0; g < nl_; ++g) {
    const int32_t q0 = group_ptr_[static_cast<size_t>(g)],
                  q1 = group_ptr_[static_cast<size_t>(g) + 1];
    for (int32_t q = q0; q < q1; ++q) {
      v.clear();
      for (RowMajor::InnerIterator it(Gr, slot_row_[static_cast<size_t>(q)]); it; ++it) {
        if (sparse_index_[static_cast<size_t>(it.col())] >= 0) v.push_back(it.value());
      }
      if (q == q0) {  // a_g: the values of S_'s column ns_ + g, in order
        a = v;
        std::copy(a.begin(), a.end(), S_.valuePtr() + S_.outerIndexPtr()[ns_ + g]);
        continue;
      }
      const double alpha = multiple_of(v.data(), a.data(), static_cast<int32_t>(v.size()));
      if (alpha == 0.0) return false;
      slot_alpha_[static_cast<size_t>(q)] = alpha;
    }
  }
  const int32_t kd = num_dense_columns();
  dense_coef_.setZero(static_cast<Eigen::Index>(slot_row_.size()), kd);
  for (int32_t d = 0; d < kd; ++d) {
    for (SparseMatrix::InnerIterator it(p.G, dense_[static_cast<size_t>(d)]); it; ++it) {
      const int32_t slot = slot_of_row_[static_cast<size_t>(it.row())];
      if (slot >= 0) dense_coef_(slot, d) = it.value() / slot_alpha_[static_cast<size_t>(slot)];
    }
  }
  return true;
}

// ω_g, the border rows ĉ_g' and the corner correction of the header, for scaling W.
void KktSystem::assemble_row_groups(const NtScaling& W) {
  const int32_t kd = num_dense_columns();
  omega_.assign(static_cast<size_t>(nl_), 0.0);
  slot_mu_.resize(slot_row_.size());
  for (size_t q = 0; q < slot_row_.size(); ++q) {
    const double w = W.w[slot_row_[q]];
    slot_mu_[q] = slot_alpha_[q] * slot_alpha_[q] / (w * w);  // μ_r = α_r² W_r^{-2}
  }
  Eigen::VectorXd dv(kd), diff(kd);
  for (int32_t g = 0; g < nl_; ++g) {
    const int32_t q0 = group_ptr_[static_cast<size_t>(g)],
                  q1 = group_ptr_[static_cast<size_t>(g) + 1];
    auto d_of = [&](int32_t q) { return slot_mu_[static_cast<size_t>(q)]; };
    double om = 0.0;
    dv.setZero();
    for (int32_t q = q0; q < q1; ++q) {
      om += d_of(q);
      if (kd > 0) dv.noalias() += d_of(q) * dense_coef_.row(q).transpose();
    }
    omega_[static_cast<size_t>(g)] = om;
    if (kd == 0) continue;
    B_.row(ns_ + g).head(kd) = (dv / om).transpose();
    for (int32_t a = q0; a < q1; ++a) {
      for (int32_t b = a + 1; b < q1; ++b) {
        diff = (dense_coef_.row(a) - dense_coef_.row(b)).transpose();
        C_.topLeftCorner(kd, kd).noalias() += (d_of(a) * d_of(b) / om) * diff * diff.transpose();
      }
    }
  }
}

// Right-hand side of the group rows and the dense-column terms of the grouped rows' rz, with
// ρ'_r = rz_r / α_r:  ρ_g = Σ_r μ_r ρ'_r / ω_g,  f_d += Σ_r μ_r ρ'_r (v_r - ĉ_g),
// v_r - ĉ_g = Σ_q μ_q (v_r - v_q) / ω_g (no cancellation).
void KktSystem::group_rhs(const Eigen::VectorXd& rz, double* rho, double* fx) const {
  const int32_t kd = num_dense_columns();
  // Groups in fixed chunks; each chunk sums its dense-column terms, the chunk sums are added
  // to fx in chunk order (the same result at any thread count).
  const int64_t chunks = (nl_ + kernels::kReductionChunk - 1) / kernels::kReductionChunk;
  std::vector<double> part(static_cast<size_t>(chunks * kd), 0.0);
  kernels::parallel_for(
      chunks,
      [&](int64_t ch) {
        double* px = part.data() + ch * kd;
        const int64_t g1 = std::min<int64_t>(nl_, (ch + 1) * kernels::kReductionChunk);
        for (int64_t g = ch * kernels::kReductionChunk; g < g1; ++g) {
          const int32_t q0 = group_ptr_[static_cast<size_t>(g)],
                        q1 = group_ptr_[static_cast<size_t>(g) + 1];
          const double om = omega_[static_cast<size_t>(g)];
          double acc = 0.0;
          for (int32_t a = q0; a < q1; ++a) {
            const auto sa = static_cast<size_t>(a);
            const double t = slot_mu_[sa] * rz[slot_row_[sa]] / slot_alpha_[sa];
            acc += t;
            for (int32_t b = q0; b < q1 && kd > 0; ++b) {
              if (b == a) continue;
              const double f = t * slot_mu_[static_cast<size_t>(b)] / om;
              for (int32_t d = 0; d < kd; ++d) px[d] += f * (dense_coef_(a, d) - dense_coef_(b, d));
            }
          }
          rho[g] = acc / om;
        }
      },
      2);
  for (int64_t ch = 0; ch < chunks; ++ch) {
    for (int32_t d = 0; d < kd; ++d) {
      fx[dense_[static_cast<size_t>(d)]] += part[static_cast<size_t>(ch * kd + d)];
    }
  }
}

// dz of the grouped rows from the group unknown ζ_g = Σ_r α_r dz_r and dx (dense part w):
//   dz_r = μ_r / (α_r ω_g) [ζ_g + Σ_{q≠r} μ_q (ρ'_q - ρ'_r + (v_r - v_q)'w)].
void KktSystem::group_dz(const Eigen::VectorXd& rz,
                         const double* zeta,
                         const Eigen::VectorXd& dx,
                         Eigen::VectorXd& dz) const {
  const int32_t kd = num_dense_columns();
  kernels::parallel_for(nl_, [&](int64_t g) {  // each group writes only its own rows
    const int32_t q0 = group_ptr_[static_cast<size_t>(g)],
                  q1 = group_ptr_[static_cast<size_t>(g) + 1];
    const double om = omega_[static_cast<size_t>(g)];
    for (int32_t a = q0; a < q1; ++a) {
      const auto sa = static_cast<size_t>(a);
      const int32_t ra = slot_row_[sa];
      const double rho_a = rz[ra] / slot_alpha_[sa];
      double v = zeta[g];
      for (int32_t b = q0; b < q1; ++b) {
        if (b == a) continue;
        const auto sb = static_cast<size_t>(b);
        double t = rz[slot_row_[sb]] / slot_alpha_[sb] - rho_a;
        for (int32_t d = 0; d < kd; ++d)
          t += (dense_coef_(a, d) - dense_coef_(b, d)) * dx[dense_[static_cast<size_t>(d)]];
        v += slot_mu_[sb] * t;
      }
      dz[ra] = slot_mu_[sa] / (slot_alpha_[sa] * om) * v;
    }
  });
}

kernels::FactorStatus KktSystem::factor_sparse(double beta) {
  if (!qd_) return chol_.factorize(H_, beta);
  double* v = S_.valuePtr();
  std::copy(H_.valuePtr(), H_.valuePtr() + H_.nonZeros(), v);
  const int32_t* outer = S_.outerIndexPtr();
  for (int32_t j = 0; j < ns_; ++j) v[outer[j + 1] - 1] += beta;  // diagonal is last
  for (int32_t g = 0; g < nl_; ++g) {
    v[outer[ns_ + g + 1] - 1] = -(1.0 / omega_[static_cast<size_t>(g)] + settings_.static_reg);
  }
  return own_ldl_ ? sldl_.factorize(S_, nl_) : ldl_.factorize(S_, nl_);
}

kernels::FactorStatus KktSystem::sparse_solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) {
  num_solves_ += B.cols();
  if (!qd_) return chol_.solve(B, X);
  return own_ldl_ ? sldl_.solve(B, X) : ldl_.solve(B, X);
}

kernels::FactorStatus KktSystem::sparse_solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  ++num_solves_;
  if (!qd_) return chol_.solve(b, x);
  return own_ldl_ ? sldl_.solve(b, x) : ldl_.solve(b, x);
}

}  // namespace bdflat::ipm
