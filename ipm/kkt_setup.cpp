// KktSystem setup: dense-column detection, per-block column lists, the upper CSC pattern
// of H_ss, the GatherMap (block contributions + P -> values) and the CHOLMOD analysis.
// Runs once per problem pattern; load_values() runs once per solve.
#include <algorithm>
#include <numeric>
#include <string>

#include "ipm/kkt_system.h"
#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {
namespace {

using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;

// Columns of G with more than max(min_nnz, factor * nnz/n) entries, largest first, capped.
std::vector<int32_t> detect_dense(const SparseMatrix& G, const Settings& s) {
  std::vector<int32_t> dense;
  const auto n = static_cast<int32_t>(G.cols());
  if (!s.dense_columns || n == 0) return dense;
  const double thr = std::max(static_cast<double>(s.dense_column_min_nnz),
                              s.dense_column_factor * static_cast<double>(G.nonZeros()) / n);
  for (int32_t j = 0; j < n; ++j) {
    if (G.outerIndexPtr()[j + 1] - G.outerIndexPtr()[j] > thr) dense.push_back(j);
  }
  auto cnt = [&](int32_t j) { return G.outerIndexPtr()[j + 1] - G.outerIndexPtr()[j]; };
  std::stable_sort(dense.begin(), dense.end(),
                   [&](int32_t a, int32_t b) { return cnt(a) > cnt(b); });
  if (static_cast<int32_t>(dense.size()) > s.max_dense_columns)
    dense.resize(static_cast<size_t>(s.max_dense_columns));
  std::sort(dense.begin(), dense.end());
  return dense;
}

}  // namespace

int64_t KktSystem::target_of(int32_t ja, int32_t jc) const {
  const int32_t sa = sparse_index_[static_cast<size_t>(ja)],
                sc = sparse_index_[static_cast<size_t>(jc)];
  const int64_t nnz = H_.nonZeros(), ns = ns_, kd = num_dense_columns();
  if (sa >= 0 && sc >= 0) return kernels::value_position(H_, std::min(sa, sc), std::max(sa, sc));
  if (sa >= 0) return nnz + dense_index_[static_cast<size_t>(jc)] * ns + sa;
  if (sc >= 0) return nnz + dense_index_[static_cast<size_t>(ja)] * ns + sc;
  const int64_t da = dense_index_[static_cast<size_t>(ja)],
                dc = dense_index_[static_cast<size_t>(jc)];
  return nnz + ns * kd + std::min(da, dc) * kd + std::max(da, dc);
}

void KktSystem::split_variables(const Problem& p) {
  dense_ = detect_dense(p.G, settings_);
  sparse_index_.assign(static_cast<size_t>(n_), -1);
  dense_index_.assign(static_cast<size_t>(n_), -1);
  sparse_vars_.clear();
  for (size_t d = 0; d < dense_.size(); ++d) {
    dense_index_[static_cast<size_t>(dense_[d])] = static_cast<int32_t>(d);
  }
  for (int32_t j = 0; j < n_; ++j) {
    if (dense_index_[static_cast<size_t>(j)] < 0) {
      sparse_index_[static_cast<size_t>(j)] = static_cast<int32_t>(sparse_vars_.size());
      sparse_vars_.push_back(j);
    }
  }
  ns_ = static_cast<int32_t>(sparse_vars_.size());
}

// Blocks: one per orthant row, one per SOC, each with the sorted columns its rows touch.
::bdflat::Status KktSystem::build_blocks(const Problem& p) {
  blocks_.clear();
  block_of_row_.assign(static_cast<size_t>(m_), -1);  // -1: unreduced row (qd_)
  for (int32_t i = 0; i < K_.nonneg(); ++i) {
    if (slot_of_row_[static_cast<size_t>(i)] < 0) blocks_.push_back({i, 1, -1, 0, 0, 0, 0});
  }
  for (int32_t k = 0; k < K_.num_soc(); ++k) {
    blocks_.push_back({K_.soc_offset(k), K_.soc_dim(k), k, 0, 0, 0, 0});
  }
  const RowMajor Gr = p.G;
  cols_.clear();
  int64_t g0 = 0, c0 = 0;
  for (size_t b = 0; b < blocks_.size(); ++b) {
    Block& B = blocks_[b];
    B.col0 = static_cast<int64_t>(cols_.size());
    for (int32_t i = B.row0; i < B.row0 + B.rows; ++i) {
      block_of_row_[static_cast<size_t>(i)] = static_cast<int32_t>(b);
      cols_.insert(cols_.end(), Gr.innerIndexPtr() + Gr.outerIndexPtr()[i],
                   Gr.innerIndexPtr() + Gr.outerIndexPtr()[i + 1]);
    }
    std::sort(cols_.begin() + B.col0, cols_.end());
    cols_.erase(std::unique(cols_.begin() + B.col0, cols_.end()), cols_.end());
    B.ncols = static_cast<int32_t>(static_cast<int64_t>(cols_.size()) - B.col0);
    B.g0 = g0;
    B.c0 = c0;
    const int64_t g = static_cast<int64_t>(B.rows) * B.ncols,
                  c = static_cast<int64_t>(B.ncols) * (B.ncols + 1) / 2;
    // Each block holds its rows of G densely over the variables they touch, and adds all
    // their pairs to H (a pattern pair of 8 bytes, a gather target of 8, a value of 8):
    // checked before any of it is allocated, like the border (Settings::max_dense_border_mib).
    if (const double mib =
            (8.0 * static_cast<double>(g) + 24.0 * static_cast<double>(c)) / (1024.0 * 1024.0);
        mib > settings_.max_dense_border_mib) {
      return make_error(
          ErrorCode::kInvalidArgument,
          (B.soc >= 0
               ? "second-order cone " + std::to_string(B.soc) + " (rows " + std::to_string(B.row0) +
                     "..., dimension " + std::to_string(B.rows) + ")"
               : std::string("a nonnegative row")) +
              " couples " + std::to_string(B.ncols) +
              " variables: its dense block of the KKT "
              "matrix needs " +
              std::to_string(static_cast<int64_t>(mib)) + " MiB (limit max_dense_border_mib " +
              std::to_string(static_cast<int64_t>(settings_.max_dense_border_mib)) +
              "); the IPM forms each cone's block densely, so pose a large cone such as the "
              "epigraph of a quadratic objective through P");
    }
    g0 += g;
    c0 += c;
  }
  gloc_.assign(static_cast<size_t>(g0), 0.0);
  num_block_contrib_ = c0;
  return ::bdflat::ok();
}

// Pattern of H_ss: sparse-sparse pairs of every block and of P.
void KktSystem::build_pattern(const Problem& p) {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  auto add_pair = [&](int32_t ja, int32_t jc) {
    const int32_t sa = sparse_index_[static_cast<size_t>(ja)],
                  sc = sparse_index_[static_cast<size_t>(jc)];
    if (sa >= 0 && sc >= 0) pairs.emplace_back(std::min(sa, sc), std::max(sa, sc));
  };
  for (const Block& B : blocks_) {
    const int32_t* c = cols_.data() + B.col0;
    for (int32_t b = 0; b < B.ncols; ++b) {
      for (int32_t a = 0; a <= b; ++a) add_pair(c[a], c[b]);
    }
  }
  for (int32_t j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(p.P, j); it; ++it) {
      add_pair(static_cast<int32_t>(it.row()), j);
    }
  }
  H_ = kernels::upper_pattern(ns_, pairs);
}

// Gather targets: block pairs in (block, a <= b) order, then P's stored entries in order.
void KktSystem::build_gather_map(const Problem& p) {
  const int64_t kd = num_dense_columns(), c0 = num_block_contrib_;
  std::vector<int64_t> target(static_cast<size_t>(c0 + p.P.nonZeros()));
  kernels::parallel_for(static_cast<int64_t>(blocks_.size()), [&](int64_t bi) {
    const Block& B = blocks_[static_cast<size_t>(bi)];
    const int32_t* c = cols_.data() + B.col0;
    for (int32_t b = 0; b < B.ncols; ++b) {
      for (int32_t a = 0; a <= b; ++a) {
        target[static_cast<size_t>(B.c0 + b * (b + 1) / 2 + a)] = target_of(c[a], c[b]);
      }
    }
  });
  int64_t q = c0;
  for (int32_t j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(p.P, j); it; ++it) {
      target[static_cast<size_t>(q++)] = target_of(static_cast<int32_t>(it.row()), j);
    }
  }
  const int64_t num_values = H_.nonZeros() + ns_ * kd + kd * kd;
  gather_ = kernels::GatherMap(target, num_values);
  contrib_.assign(target.size(), 0.0);
  values_.assign(static_cast<size_t>(num_values), 0.0);
}

::bdflat::Status KktSystem::setup(const Problem& p,
                                  const ConeSet& K,
                                  const Settings& s,
                                  Timings& t) {
  settings_ = s;
  set_refine_tolerance(s.refine_reltol, s.refine_abstol);
  K_ = K;
  n_ = p.num_variables();
  m_ = static_cast<int32_t>(p.G.rows());
  p_ = static_cast<int32_t>(p.A.rows());
  split_variables(p);
  G_rows_ = p.G;
  build_row_groups();
  qd_ = choose_quasidefinite();
  if (!qd_) clear_row_groups();
  nr_ = ns_ + nl_;
  // The border B (nr x k), Z = H^{-1}B (and D^{-1}L^{-1}PB with our LDL'), the corner C and
  // its LU (k x k): checked before any of it is allocated (Settings::max_dense_border_mib).
  const double k = num_dense_columns() + p_;
  const double border_mib = 8.0 * (3.0 * nr_ * k + 3.0 * k * k) / (1024.0 * 1024.0);
  if (border_mib > s.max_dense_border_mib) {
    return make_error(
        ErrorCode::kInvalidArgument,
        "the KKT border of " + std::to_string(p_) + " equality rows and " +
            std::to_string(num_dense_columns()) + " dense columns needs " +
            std::to_string(static_cast<int64_t>(border_mib)) + " MiB of dense storage (" +
            std::to_string(nr_) + " x " + std::to_string(static_cast<int64_t>(k)) +
            "; limit max_dense_border_mib " +
            std::to_string(static_cast<int64_t>(s.max_dense_border_mib)) +
            "): the IPM keeps equality rows dense, pose most of them as inequalities");
  }
  if (::bdflat::Status st = build_blocks(p); !st) return st;
  build_pattern(p);
  build_gather_map(p);
  if (qd_) build_quasidefinite_pattern();
  // Symbolic analysis, once per pattern.
  chol_ = kernels::SpdFactorization(kernels::FactorSettings{s.ordering, true});
  ldl_ = kernels::QuasidefiniteLdl();
  sldl_ = kernels::SupernodalLdl();
  own_ldl_ =
      qd_ && s.kkt_method != KktMethod::kQuasidefiniteMumps;  // kAuto: ours (measured 2x faster)
  if (nr_ > 0) {
    kernels::Timer timer;
    const kernels::FactorStatus st = !qd_       ? chol_.analyze(H_)
                                     : own_ldl_ ? sldl_.analyze(S_, s.ordering)
                                                : ldl_.analyze(S_, s.ordering);
    t.analyze_s += timer.seconds();
    if (st != kernels::FactorStatus::kOk) {
      return make_error(ErrorCode::kNumerical,
                        std::string(qd_ ? "LDL' analysis of the quasidefinite KKT matrix (n = "
                                        : "CHOLMOD analysis of the normal matrix (n = ") +
                            std::to_string(nr_) + ") failed: " + kernels::to_string(st));
    }
    ++t.analyses;
  }
  return ::bdflat::ok();
}

bool KktSystem::load_values(const Problem& p) {
  G_ = p.G;
  G_rows_ = p.G;
  A_ = p.A;
  const SparseMatrix Pt = p.P.transpose();
  P_full_ = p.P + Pt;
  for (int32_t j = 0; j < n_; ++j) {  // the diagonal was added twice
    for (SparseMatrix::InnerIterator it(P_full_, j); it; ++it) {
      if (it.row() == j) it.valueRef() *= 0.5;
    }
  }
  std::fill(gloc_.begin(), gloc_.end(), 0.0);
  kernels::parallel_for(n_, [&](int64_t j) {
    for (SparseMatrix::InnerIterator it(p.G, static_cast<Eigen::Index>(j)); it; ++it) {
      const int32_t b = block_of_row_[static_cast<size_t>(it.row())];
      if (b < 0) continue;  // grouped row: its values go to S_
      const Block& B = blocks_[static_cast<size_t>(b)];
      const int32_t* c = cols_.data() + B.col0;
      const auto lc = std::lower_bound(c, c + B.ncols, static_cast<int32_t>(j)) - c;
      gloc_[static_cast<size_t>(B.g0 + lc * B.rows + (it.row() - B.row0))] = it.value();
    }
  });
  std::copy(p.P.valuePtr(), p.P.valuePtr() + p.P.nonZeros(), contrib_.begin() + num_block_contrib_);
  return !qd_ || load_quasidefinite_values(p);
}

}  // namespace bdflat::ipm
