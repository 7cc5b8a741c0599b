// SupernodalLdl, numeric half: left-looking supernodal LDL' without pivoting and the
// triangular solves. Supernode s: zero its block, add its entries of A, subtract the updates
// L_d(r, :) D_d L_d(c, :)' of its descendants d (ascending d), then a blocked dense LDL' of the
// ncol(s) columns over all nrow(s) rows (panels of kPanel columns, trailing update by GEMM).
// The subtrees of the schedule run in parallel (each writes only its own blocks and reads only
// finished descendants), then the top of the tree in ascending order. See supernodal_ldl.h.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "kernels/blas_info.h"
#include "kernels/blas_symbols.h"
#include "kernels/parallel_for.h"
#include "kernels/supernodal_ldl_impl.h"
#include "kernels/thread_pool.h"

namespace bdflat::kernels {
namespace {

using Impl = SupernodalLdl::Impl;
using ConstMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using Map = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

constexpr int64_t kBlasMinFlops =
    int64_t{16} * 1024;  // smaller products: Eigen (no BLAS call overhead)

// C (m x n, ldc) = beta C + alpha A B' with A m x k (lda), B n x k (ldb); beta is 0 or 1.
void gemm_nt(int m,
             int n,
             int k,
             double alpha,
             const double* A,
             int lda,
             const double* B,
             int ldb,
             double beta,
             double* C,
             int ldc) {
  if (m <= 0 || n <= 0 || k <= 0) return;
  if (static_cast<int64_t>(m) * n * k < kBlasMinFlops) {
    const ConstMap a(A, m, k, Eigen::OuterStride<>(lda)), b(B, n, k, Eigen::OuterStride<>(ldb));
    Map c(C, m, n, Eigen::OuterStride<>(ldc));
    if (beta == 0.0) {
      c.noalias() = alpha * a * b.transpose();
    } else {
      c.noalias() += alpha * a * b.transpose();
    }
    return;
  }
  dgemm_("N", "T", &m, &n, &k, &alpha, A, &lda, B, &ldb, &beta, C, &ldc);
}

// Per-thread scratch of one factorization, left uninitialized (every entry is written before
// it is read: relmap per supernode, c and w per update / panel).
struct Workspace {
  std::unique_ptr<int32_t[]> relmap;  // row (permuted) -> local row of the current supernode
  std::unique_ptr<double[]> c, w;
  explicit Workspace(const Impl& s)
      : relmap(std::make_unique_for_overwrite<int32_t[]>(static_cast<size_t>(s.n))),
        c(std::make_unique_for_overwrite<double[]>(
            static_cast<size_t>(std::max<int64_t>(s.max_c, 1)))),
        w(std::make_unique_for_overwrite<double[]>(
            static_cast<size_t>(std::max<int64_t>(s.max_w, 1)))) {}
};

// Subtracts descendant u.d's update from target supernode t (block Lt, nrow nt).
void apply_update(
    const Impl& s, const Impl::Update& u, int32_t t, double* Lt, int32_t nt, Workspace& ws) {
  const int32_t ncd = s.ncol(u.d), nd = s.nrow(u.d);
  const int32_t m = nd - u.p1, k = u.p2 - u.p1;
  const double* Ld = s.x.data() + s.px[u.d];
  const double* Dd = s.d.data() + s.super[u.d];
  const int32_t* rd = s.rows.data() + s.pi[u.d];
  double* W = ws.w.get();
  for (int32_t j = 0; j < ncd; ++j) {
    for (int32_t i = 0; i < k; ++i)
      W[i + j * k] = Ld[u.p1 + i + static_cast<int64_t>(j) * nd] * Dd[j];
  }
  double* C = ws.c.get();
  gemm_nt(m, k, ncd, 1.0, Ld + u.p1, nd, W, k, 0.0, C, m);
  const int32_t c0 = s.super[t];
  for (int32_t j = 0; j < k; ++j) {
    double* dst = Lt + static_cast<int64_t>(rd[u.p1 + j] - c0) * nt;
    const double* src = C + static_cast<int64_t>(j) * m;
    for (int32_t i = j; i < m; ++i) dst[ws.relmap[static_cast<size_t>(rd[u.p1 + i])]] -= src[i];
  }
}

// A(j1 + c0 :, j1 + c0 : j1 + c1) -= L(j1 + c0 :, j0 : j0 + b) W(c0 : c1, :)' (the lower part of
// the trailing update's column range [c0, c1), W = L(j1:nc, j0:j0+b) D, ld ntr).
void trailing_piece(double* L,
                    int32_t nr,
                    int32_t j0,
                    int32_t j1,
                    int32_t b,
                    const double* W,
                    int32_t ntr,
                    int32_t c0,
                    int32_t c1) {
  const int32_t r0 = j1 + c0;
  gemm_nt(nr - r0, c1 - c0, b, -1.0, L + r0 + static_cast<int64_t>(j0) * nr, nr, W + c0, ntr, 1.0,
          L + r0 + static_cast<int64_t>(j1 + c0) * nr, nr);
}

// Dense LDL' (no pivoting) of the nr x nc block L (column-major, ld nr): pivots into D. With
// split, each trailing update is two fixed column pieces run by two threads when there are
// (the same two GEMM calls at any thread count, so the same result).
bool dense_ldl(double* L, int32_t nr, int32_t nc, double* D, Workspace& ws, bool split = false) {
  for (int32_t j0 = 0; j0 < nc; j0 += kPanel) {
    const int32_t j1 = std::min(nc, j0 + kPanel);
    for (int32_t j = j0; j < j1; ++j) {
      double* cj = L + static_cast<int64_t>(j) * nr;
      const double dj = cj[j];
      if (!std::isfinite(dj) || std::abs(dj) < std::numeric_limits<double>::min()) return false;
      D[j] = dj;
      const double inv = 1.0 / dj;
      for (int32_t i = j + 1; i < nr; ++i) cj[i] *= inv;
      for (int32_t c = j + 1; c < j1; ++c) {  // A(i, c) -= l_ij d_j l_cj within the panel
        const double f = cj[c] * dj;
        double* cc = L + static_cast<int64_t>(c) * nr;
        for (int32_t i = c; i < nr; ++i) cc[i] -= cj[i] * f;
      }
    }
    if (j1 < nc) {  // A(j1:, j1:nc) -= L(j1:, j0:j1) D L(j1:nc, j0:j1)'
      const int32_t b = j1 - j0, mt = nr - j1, ntr = nc - j1;
      double* W = ws.w.get();
      for (int32_t c = 0; c < b; ++c) {
        for (int32_t i = 0; i < ntr; ++i) {
          W[i + c * ntr] = L[j1 + i + static_cast<int64_t>(j0 + c) * nr] * D[j0 + c];
        }
      }
      if (!split || ntr < 2 * kPanel) {
        gemm_nt(mt, ntr, b, -1.0, L + j1 + static_cast<int64_t>(j0) * nr, nr, W, ntr, 1.0,
                L + j1 + static_cast<int64_t>(j1) * nr, nr);
        continue;
      }
      const int32_t h = ntr / 2;
      parallel_for(
          2,
          [&](int64_t piece) {
            trailing_piece(L, nr, j0, j1, b, W, ntr, piece == 0 ? 0 : h, piece == 0 ? h : ntr);
          },
          2);
    }
  }
  return true;
}

// Zeroes supernode t's block and adds its entries of A.
double* gather_block(Impl& s, const double* a, int32_t t) {
  double* Lt = s.x.data() + s.px[t];
  std::memset(Lt, 0,
              sizeof(double) * static_cast<size_t>(s.ncol(t)) * static_cast<size_t>(s.nrow(t)));
  for (int64_t k = s.a_ptr[t]; k < s.a_ptr[t + 1]; ++k) {
    const int64_t q = s.a_q[static_cast<size_t>(k)];
    s.x[static_cast<size_t>(s.dest[static_cast<size_t>(q)])] += a[q];
  }
  return Lt;
}

void set_relmap(const Impl& s, int32_t t, Workspace& ws) {
  for (int32_t i = 0; i < s.nrow(t); ++i) ws.relmap[static_cast<size_t>(s.rows[s.pi[t] + i])] = i;
}

bool factor_supernode(Impl& s, const double* a, int32_t t, Workspace& ws) {
  double* Lt = gather_block(s, a, t);
  set_relmap(s, t, ws);
  for (int64_t u = s.upd_ptr[t]; u < s.upd_ptr[t + 1]; ++u) {
    apply_update(s, s.upd[static_cast<size_t>(u)], t, Lt, s.nrow(t), ws);
  }
  return dense_ldl(Lt, s.nrow(t), s.ncol(t), s.d.data() + s.super[t], ws);
}

// A top supernode (factored after the parallel phase) on two threads: its updates in two fixed
// halves (the second into a scratch block added afterwards) and split trailing updates. The
// partition depends only on the structure, so the result is the same at any thread count.
bool factor_top_supernode(
    Impl& s, const double* a, int32_t t, Workspace (&ws)[2], std::vector<double>& scratch) {
  const int32_t nc = s.ncol(t), nr = s.nrow(t);
  const int64_t u0 = s.upd_ptr[t], u1 = s.upd_ptr[t + 1];
  const int64_t um = s.split_mid[static_cast<size_t>(t)];
  if (um < 0) return factor_supernode(s, a, t, ws[0]);
  double* Lt = gather_block(s, a, t);
  const size_t block = static_cast<size_t>(nc) * static_cast<size_t>(nr);
  scratch.assign(block, 0.0);
  parallel_for(
      2,
      [&](int64_t piece) {
        Workspace& w = ws[piece];
        set_relmap(s, t, w);
        double* dst = piece == 0 ? Lt : scratch.data();
        for (int64_t u = piece == 0 ? u0 : um; u < (piece == 0 ? um : u1); ++u) {
          apply_update(s, s.upd[static_cast<size_t>(u)], t, dst, nr, w);
        }
      },
      2);
  for (size_t i = 0; i < block; ++i) Lt[i] += scratch[i];
  return dense_ldl(Lt, nr, nc, s.d.data() + s.super[t], ws[0], true);
}

}  // namespace

FactorStatus SupernodalLdl::factorize(const SparseMatrix& upper, int64_t expected_negative) {
  Impl& s = *impl_;
  s.have_factor = false;
  if (!s.have_analysis) return FactorStatus::kNotAnalyzed;
  if (upper.cols() != s.n || upper.nonZeros() != static_cast<int64_t>(s.inner_orig.size()) ||
      !std::equal(s.outer_orig.begin(), s.outer_orig.end(), upper.outerIndexPtr()) ||
      !std::equal(s.inner_orig.begin(), s.inner_orig.end(), upper.innerIndexPtr())) {
    return FactorStatus::kInvalidInput;
  }
  const double* a = upper.valuePtr();
  std::atomic<bool> failed{false};
  const auto ntasks = static_cast<int32_t>(s.task_root.size());
  // BLAS single-threaded throughout: in the parallel phase our threads own the cores, and
  // OpenBLAS's threads woken for the top fronts spin ~0.1 s after each call (sched_yield),
  // slowing the solves that follow (measured at 100K triangles: IPM 20.0 s with BLAS threads
  // in the top phase, 18.4 s without).
  const ScopedBlasThreads one_blas_thread(1);
  parallel_team(ntasks, 1, [&](detail::WorkCounter& work) {  // one workspace per thread
    Workspace ws(s);
    int64_t k = 0, end = 0;
    while (work.take(k, end)) {
      const int32_t r = s.task_root[static_cast<size_t>(k)];
      for (int32_t t = s.first_desc[static_cast<size_t>(r)]; t <= r && !failed.load(); ++t) {
        if (!factor_supernode(s, a, t, ws)) failed = true;
      }
    }
  });
  if (failed) return FactorStatus::kNotPositiveDefinite;
  Workspace ws[2] = {Workspace(s), Workspace(s)};
  std::vector<double> scratch;
  for (int32_t t : s.top) {
    if (!factor_top_supernode(s, a, t, ws, scratch)) return FactorStatus::kNotPositiveDefinite;
  }
  s.negative = std::count_if(s.d.begin(), s.d.end(), [](double v) { return v < 0.0; });
  if (s.negative != expected_negative) return FactorStatus::kNotPositiveDefinite;
  s.have_factor = true;
  return FactorStatus::kOk;
}

namespace {

// Calls f(task, lo, hi) for every parallel subtree [lo, hi] of the schedule (supernodes in
// postorder), on the pool's threads; each call must only write data owned by its subtree.
template <class F>
void for_each_subtree(const Impl& s, F&& f) {
  const auto ntasks = static_cast<int32_t>(s.task_root.size());
  parallel_for(
      ntasks,
      [&](int64_t task) {
        const int32_t hi = s.task_root[static_cast<size_t>(task)];
        f(static_cast<int32_t>(task), s.first_desc[static_cast<size_t>(hi)], hi);
      },
      2);
}

// Per-thread scratch of the triangular passes: the below-diagonal rows of one supernode for
// each right-hand side (grown on demand, never shrunk).
double* pass_scratch(int64_t size) {
  thread_local std::vector<double> scratch;
  if (static_cast<int64_t>(scratch.size()) < size) scratch.resize(static_cast<size_t>(size));
  return scratch.data();
}

// y(t's columns) := L_tt^{-1} y for the unit lower diagonal block of supernode t, column by
// column (zero entries skipped), for each of the k right-hand sides.
void forward_diagonal(const Impl& s, int32_t t, double* Y, int64_t k) {
  const int64_t n = s.n;
  const int32_t nc = s.ncol(t), nr = s.nrow(t), c0 = s.super[t];
  const double* Lt = s.x.data() + s.px[t];
  for (int32_t j = 0; j < nc; ++j) {
    const double* lj = Lt + static_cast<int64_t>(j) * nr;
    for (int64_t r = 0; r < k; ++r) {
      double* y = Y + r * n;
      const double yj = y[c0 + j];
      if (yj == 0.0) continue;
      for (int32_t i = j + 1; i < nc; ++i) y[c0 + i] -= lj[i] * yj;
    }
  }
}

// A large top supernode (run one after another, all threads available) splits the products
// below its diagonal block into fixed blocks of kPassBlock rows (forward) or columns
// (backward) over the threads. Each entry is the same sum either way, so the result does
// not depend on the split.
constexpr int32_t kPassBlock = 256;
constexpr int64_t kTopParallelMin = 32768;  // below-diagonal entries of a supernode

// Calls f(lo, hi) once for [0, count), or with `parallel` for its fixed blocks on all threads.
template <class F>
void pass_ranges(int32_t count, bool parallel, F&& f) {
  if (!parallel) {
    f(0, count);
    return;
  }
  const int64_t blocks = (count + kPassBlock - 1) / kPassBlock;
  parallel_for(
      blocks,
      [&](int64_t b) {
        const auto lo = static_cast<int32_t>(b * kPassBlock);
        f(lo, std::min(count, lo + kPassBlock));
      },
      2);
}

// Forward substitution of supernode t on Y (n x k, permuted order): the unit lower diagonal
// block column by column, then the rows below it as one contiguous product u = L(nc:, :) y(t)
// per right-hand side (vectorizable; one scattered update of each row instead of ncol(t)).
// Rows at or beyond `split` (the end of t's parallel subtree) belong to top supernodes: their
// updates go to buf (indexed by top_pos, ntop per right-hand side) instead, so that
// concurrent subtrees never write the same entry. split = n: no buffer (the top itself).
void forward_supernode(
    const Impl& s, int32_t t, double* Y, int64_t k, int32_t split, double* buf, bool parallel) {
  const int64_t n = s.n, ntop = static_cast<int64_t>(s.top_cols.size());
  const int32_t nc = s.ncol(t), nr = s.nrow(t), c0 = s.super[t], nb = nr - nc;
  const double* Lt = s.x.data() + s.px[t];
  const int32_t* rt = s.rows.data() + s.pi[t];
  const int32_t mid = static_cast<int32_t>(std::lower_bound(rt + nc, rt + nr, split) - rt);
  forward_diagonal(s, t, Y, k);
  double* U = pass_scratch(static_cast<int64_t>(nb) * k);
  pass_ranges(nb, parallel, [&](int32_t i0, int32_t i1) {
    for (int64_t r = 0; r < k; ++r) std::fill(U + r * nb + i0, U + r * nb + i1, 0.0);
    for (int32_t j = 0; j < nc; ++j) {  // each column of L read once for all right-hand sides
      const double* lb = Lt + static_cast<int64_t>(j) * nr + nc;
      for (int64_t r = 0; r < k; ++r) {
        const double yj = Y[r * n + c0 + j];
        if (yj == 0.0) continue;
        double* u = U + r * nb;
        for (int32_t i = i0; i < i1; ++i) u[i] += lb[i] * yj;
      }
    }
  });
  for (int64_t r = 0; r < k; ++r) {
    double* y = Y + r * n;
    const double* u = U + r * nb;
    for (int32_t i = nc; i < mid; ++i) y[rt[i]] -= u[i - nc];
    if (mid == nr) continue;
    // Rows at or past `split` exist only in the subtree passes, which always pass a buffer.
    double* b = buf + r * ntop;
    for (int32_t i = mid; i < nr; ++i) {
      // NOLINTNEXTLINE(clang-analyzer-core.NullDereference)
      b[s.top_pos[static_cast<size_t>(rt[i])]] -= u[i - nc];
    }
  }
}

// sum_i a[i] b[i] with four interleaved partial sums, added in a fixed order (the same at
// any thread count; the independent sums let the loop pipeline and vectorize).
inline double dot4(const double* a, const double* b, int32_t len) {
  double p0 = 0.0, p1 = 0.0, p2 = 0.0, p3 = 0.0;
  int32_t i = 0;
  for (; i + 4 <= len; i += 4) {
    p0 += a[i] * b[i];
    p1 += a[i + 1] * b[i + 1];
    p2 += a[i + 2] * b[i + 2];
    p3 += a[i + 3] * b[i + 3];
  }
  for (; i < len; ++i) p0 += a[i] * b[i];
  return (p0 + p1) + (p2 + p3);
}

// Backward substitution of supernode t: the rows below its diagonal block (ancestors, already
// final) are gathered once per right-hand side, then each column is one contiguous dot with
// them plus the diagonal block. With `parallel` (a large top supernode) the dots of all
// columns are computed first, in column blocks on all threads; the arithmetic is the same.
void backward_supernode(const Impl& s, int32_t t, double* Y, int64_t k, bool parallel) {
  const int64_t n = s.n;
  const int32_t nc = s.ncol(t), nr = s.nrow(t), c0 = s.super[t], nb = nr - nc;
  const double* Lt = s.x.data() + s.px[t];
  const int32_t* rt = s.rows.data() + s.pi[t];
  double* G = pass_scratch(static_cast<int64_t>(nb + (parallel ? nc : 0)) * k);
  double* V = G + static_cast<int64_t>(nb) * k;  // parallel: V(j, r) = L(nc:, j)' g_r
  for (int64_t r = 0; r < k; ++r) {
    const double* y = Y + r * n;
    double* g = G + r * nb;
    for (int32_t i = 0; i < nb; ++i) g[i] = y[rt[nc + i]];
  }
  if (parallel) {
    pass_ranges(nc, true, [&](int32_t j0, int32_t j1) {
      for (int32_t j = j0; j < j1; ++j) {
        const double* lj = Lt + static_cast<int64_t>(j) * nr;
        for (int64_t r = 0; r < k; ++r) V[r * nc + j] = dot4(lj + nc, G + r * nb, nb);
      }
    });
  }
  for (int32_t j = nc - 1; j >= 0; --j) {
    const double* lj = Lt + static_cast<int64_t>(j) * nr;
    for (int64_t r = 0; r < k; ++r) {
      double* y = Y + r * n;
      const double below = parallel ? V[r * nc + j] : dot4(lj + nc, G + r * nb, nb);
      double acc = y[c0 + j] - below;
      for (int32_t i = j + 1; i < nc; ++i) acc -= lj[i] * y[c0 + i];
      y[c0 + j] = acc;
    }
  }
}

// A top supernode's passes run on all threads when its block below the diagonal is large.
bool split_top_pass(const Impl& s, int32_t t) {
  return static_cast<int64_t>(s.nrow(t) - s.ncol(t)) * s.ncol(t) >= kTopParallelMin;
}

// Y (n x k, permuted order) := L^{-1} Y in place. The subtrees of the schedule run in parallel
// (their updates of top rows are buffered per subtree and added in subtree order), then the
// top, so the arithmetic is the same at any thread count.
void forward_permuted(const Impl& s, double* Y, int64_t k) {
  const int64_t n = s.n, ntop = static_cast<int64_t>(s.top_cols.size());
  const auto ntasks = static_cast<int32_t>(s.task_root.size());
  std::vector<double> buf(static_cast<size_t>(ntasks * ntop * k), 0.0);
  for_each_subtree(s, [&](int32_t task, int32_t lo, int32_t hi) {
    double* b = buf.data() + static_cast<int64_t>(task) * ntop * k;
    for (int32_t t = lo; t <= hi; ++t) forward_supernode(s, t, Y, k, s.super[hi + 1], b, false);
  });
  for (int32_t task = 0; task < ntasks; ++task) {
    const double* b = buf.data() + static_cast<int64_t>(task) * ntop * k;
    for (int64_t r = 0; r < k; ++r) {
      for (int64_t p = 0; p < ntop; ++p)
        Y[r * n + s.top_cols[static_cast<size_t>(p)]] += b[r * ntop + p];
    }
  }
  for (int32_t t : s.top) forward_supernode(s, t, Y, k, s.n, nullptr, split_top_pass(s, t));
}

// Y (n x k, permuted order) := L^{-T} D^{-1} Y in place (the top first, then the subtrees in
// parallel, each reading only finished ancestors).
void backward_permuted(const Impl& s, double* Y, int64_t k) {
  const int64_t n = s.n;
  parallel_for(n, [&](int64_t i) {
    const double inv = 1.0 / s.d[static_cast<size_t>(i)];
    for (int64_t r = 0; r < k; ++r) Y[r * n + i] *= inv;
  });
  for (auto it = s.top.rbegin(); it != s.top.rend(); ++it) {
    backward_supernode(s, *it, Y, k, split_top_pass(s, *it));
  }
  for_each_subtree(s, [&](int32_t /*task*/, int32_t lo, int32_t hi) {
    for (int32_t t = hi; t >= lo; --t) backward_supernode(s, t, Y, k, false);
  });
}

}  // namespace

FactorStatus SupernodalLdl::solve_lower(const Eigen::MatrixXd& B, Eigen::MatrixXd& Y) const {
  const Impl& s = *impl_;
  if (!s.have_factor) return FactorStatus::kNotAnalyzed;
  if (B.rows() != s.n) return FactorStatus::kInvalidInput;
  const int64_t n = s.n, k = B.cols();
  Y.resize(n, k);
  parallel_for(n, [&](int64_t i) {
    for (int64_t r = 0; r < k; ++r) Y(i, r) = B(s.perm[static_cast<size_t>(i)], r);
  });
  forward_permuted(s, Y.data(), k);
  return FactorStatus::kOk;
}

FactorStatus SupernodalLdl::solve_upper(Eigen::MatrixXd& Y, Eigen::MatrixXd& X) const {
  const Impl& s = *impl_;
  if (!s.have_factor) return FactorStatus::kNotAnalyzed;
  if (Y.rows() != s.n) return FactorStatus::kInvalidInput;
  const int64_t n = s.n, k = Y.cols();
  backward_permuted(s, Y.data(), k);
  X.resize(n, k);
  parallel_for(n, [&](int64_t i) {
    for (int64_t r = 0; r < k; ++r) X(s.perm[static_cast<size_t>(i)], r) = Y(i, r);
  });
  return FactorStatus::kOk;
}

void SupernodalLdl::apply_inverse_pivots(Eigen::MatrixXd& Y) const {
  const Impl& s = *impl_;
  const int64_t n = s.n;
  parallel_for(n, [&](int64_t i) {
    const double inv = 1.0 / s.d[static_cast<size_t>(i)];
    for (Eigen::Index r = 0; r < Y.cols(); ++r) Y(i, r) *= inv;
  });
}

FactorStatus SupernodalLdl::solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const {
  Eigen::MatrixXd Y;
  if (const FactorStatus st = solve_lower(B, Y); st != FactorStatus::kOk) return st;
  return solve_upper(Y, X);
}

FactorStatus SupernodalLdl::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const {
  Eigen::MatrixXd X;
  const FactorStatus st = solve(Eigen::MatrixXd(b), X);
  if (st == FactorStatus::kOk) x = X.col(0);
  return st;
}

}  // namespace bdflat::kernels
