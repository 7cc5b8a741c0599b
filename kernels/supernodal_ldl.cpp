// SupernodalLdl, symbolic half: CHOLMOD's supernodal analysis (cholmod_analyze_p with our
// given order, postordered) is copied into our own arrays, then everything the numeric phase
// needs is precomputed once per pattern: the block layout, where each input entry goes, the
// update lists (descendant d -> target t, ascending d) and the parallel schedule (disjoint
// subtrees, then the serial top of the tree). See supernodal_ldl.h.
#include "kernels/supernodal_ldl.h"

#include <cholmod.h>

#include <algorithm>
#include <new>
#include <numeric>
#include <vector>

#include "kernels/blas_buffers.h"
#include "kernels/cholmod_view.h"
#include "kernels/fill_ordering.h"
#include "kernels/supernodal_ldl_impl.h"

namespace bdflat::kernels {
namespace {

using Impl = SupernodalLdl::Impl;

constexpr size_t kMaxTasks = 16;     // subtrees factored in parallel, at most
constexpr double kTaskShare = 0.08;  // split a subtree heavier than this share of all work
constexpr double kSplitWork = 4e6;   // top supernodes with more update + panel flops: 2 threads

// CHOLMOD's symbolic supernodal factor of `upper` in the given order; copies the supernode
// partition, the row patterns (sorted) and the final permutation into s.
FactorStatus cholmod_symbolic(const SparseMatrix& upper, std::vector<int32_t>& order, Impl& s) {
  cholmod_common c;
  cholmod_start(&c);
  c.print = 0;
  c.error_handler = nullptr;
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.nmethods = 1;
  c.method[0].ordering = CHOLMOD_GIVEN;
  c.postorder = 1;
  cholmod_sparse A = detail::cholmod_upper_view(upper);
  cholmod_factor* L = cholmod_analyze_p(&A, order.data(), nullptr, 0, &c);
  FactorStatus st = FactorStatus::kOk;
  if (L == nullptr || c.status < CHOLMOD_OK) {
    if (c.status == CHOLMOD_OUT_OF_MEMORY) {
      cholmod_free_factor(&L, &c);
      cholmod_finish(&c);
      throw std::bad_alloc();
    }
    st = FactorStatus::kFailed;
  } else if (L->is_super == 0) {
    st = FactorStatus::kFailed;
  } else {
    const auto ns = static_cast<int32_t>(L->nsuper);
    const auto* sup = static_cast<const int32_t*>(L->super);
    const auto* lpi = static_cast<const int32_t*>(L->pi);
    const auto* ls = static_cast<const int32_t*>(L->s);
    const auto* perm = static_cast<const int32_t*>(L->Perm);
    s.nsuper = ns;
    s.super.assign(sup, sup + ns + 1);
    s.pi.assign(lpi, lpi + ns + 1);
    s.rows.assign(ls, ls + lpi[ns]);
    s.perm.assign(perm, perm + s.n);
    for (int32_t k = 0; k < ns; ++k)
      std::sort(s.rows.begin() + lpi[k], s.rows.begin() + lpi[k + 1]);
  }
  cholmod_free_factor(&L, &c);
  cholmod_finish(&c);
  return st;
}

// Block layout, column -> supernode, nnz(L), flops; false if a pattern is not of the expected
// form (own columns first).
bool build_layout(Impl& s) {
  s.col_super.assign(static_cast<size_t>(s.n), -1);
  s.px.assign(static_cast<size_t>(s.nsuper) + 1, 0);
  s.nnz_l = s.flops = 0.0;
  for (int32_t k = 0; k < s.nsuper; ++k) {
    const int32_t nc = s.ncol(k), nr = s.nrow(k);
    if (nc <= 0 || nr < nc) return false;
    for (int32_t j = 0; j < nc; ++j) {
      if (s.rows[static_cast<size_t>(s.pi[k] + j)] != s.super[k] + j) return false;
      s.col_super[static_cast<size_t>(s.super[k]) + static_cast<size_t>(j)] = k;
      const double below = nr - j - 1;
      s.nnz_l += below + 1;
      s.flops += below * below + below;  // column j: rank-1 update of the rows below + scaling
    }
    s.px[k + 1] = s.px[k] + static_cast<int64_t>(nc) * nr;
  }
  return std::none_of(s.col_super.begin(), s.col_super.end(), [](int32_t v) { return v < 0; });
}

// Updates d -> t, grouped by target, ascending d within a target; checks that the rows of d
// from p1 on are contained in t's pattern (the supernodal structure theorem).
bool build_updates(Impl& s) {
  std::vector<Impl::Update> all;
  std::vector<int32_t> target;
  for (int32_t d = 0; d < s.nsuper; ++d) {
    const int32_t nc = s.ncol(d), nr = s.nrow(d);
    const int32_t* rd = s.rows.data() + s.pi[d];
    for (int32_t p = nc; p < nr;) {
      const int32_t t = s.col_super[static_cast<size_t>(rd[p])];
      int32_t q = p;
      while (q < nr && s.col_super[static_cast<size_t>(rd[q])] == t) ++q;
      all.push_back({d, p, q});
      target.push_back(t);
      p = q;
    }
  }
  s.upd_ptr.assign(static_cast<size_t>(s.nsuper) + 1, 0);
  for (int32_t t : target) ++s.upd_ptr[static_cast<size_t>(t) + 1];
  std::partial_sum(s.upd_ptr.begin(), s.upd_ptr.end(), s.upd_ptr.begin());
  s.upd.resize(all.size());
  std::vector<int64_t> fill(s.upd_ptr.begin(), s.upd_ptr.end() - 1);
  for (size_t k = 0; k < all.size(); ++k) s.upd[static_cast<size_t>(fill[target[k]]++)] = all[k];
  std::vector<int32_t> mark(static_cast<size_t>(s.n), -1);
  s.max_c = s.max_w = 0;
  for (int32_t t = 0; t < s.nsuper; ++t) {
    for (int64_t q = s.pi[t]; q < s.pi[t + 1]; ++q) mark[static_cast<size_t>(s.rows[q])] = t;
    s.max_w = std::max<int64_t>(s.max_w, int64_t{kPanel} * s.ncol(t));
    for (int64_t u = s.upd_ptr[t]; u < s.upd_ptr[t + 1]; ++u) {
      const Impl::Update& up = s.upd[static_cast<size_t>(u)];
      const int32_t nr = s.nrow(up.d);
      const int32_t* rd = s.rows.data() + s.pi[up.d];
      for (int32_t i = up.p1; i < nr; ++i) {
        if (mark[static_cast<size_t>(rd[i])] != t) return false;
      }
      s.max_c = std::max<int64_t>(s.max_c, static_cast<int64_t>(nr - up.p1) * (up.p2 - up.p1));
      s.max_w = std::max<int64_t>(s.max_w, static_cast<int64_t>(up.p2 - up.p1) * s.ncol(up.d));
    }
  }
  return true;
}

// Disjoint subtrees for the parallel phase and the serial top. Subtrees of the postordered
// tree are contiguous ranges [first_desc[s], s]; if that does not hold, everything is serial.
void build_schedule(Impl& s) {
  const auto ns = static_cast<size_t>(s.nsuper);
  std::vector<int32_t> parent(ns, -1), count(ns, 1);
  std::vector<double> work(ns, 0.0);
  s.first_desc.resize(ns);
  std::iota(s.first_desc.begin(), s.first_desc.end(), 0);
  for (int32_t k = 0; k < s.nsuper; ++k) {
    const int32_t nc = s.ncol(k), nr = s.nrow(k);
    if (nr > nc) parent[k] = s.col_super[static_cast<size_t>(s.rows[s.pi[k] + nc])];
    work[k] += static_cast<double>(nc) * nr * nr;
  }
  bool contiguous = true;
  for (int32_t k = 0; k < s.nsuper; ++k) {
    if (k - s.first_desc[k] + 1 != count[k]) contiguous = false;
    const int32_t p = parent[k];
    if (p < 0) continue;
    if (p <= k) contiguous = false;
    if (!contiguous) break;
    count[p] += count[k];
    work[p] += work[k];
    s.first_desc[p] = std::min(s.first_desc[p], s.first_desc[k]);
  }
  s.task_root.clear();
  s.top.clear();
  if (!contiguous) {
    s.split_mid.assign(ns, -1);
    s.top.resize(ns);
    std::iota(s.top.begin(), s.top.end(), 0);
    s.top_pos.resize(static_cast<size_t>(s.n));
    std::iota(s.top_pos.begin(), s.top_pos.end(), 0);
    s.top_cols = s.top_pos;
    return;
  }
  std::vector<std::vector<int32_t>> children(ns);
  double total = 0.0;
  for (int32_t k = 0; k < s.nsuper; ++k) {
    if (parent[k] >= 0) {
      children[static_cast<size_t>(parent[k])].push_back(k);
    } else {
      s.task_root.push_back(k);
      total += work[k];
    }
  }
  for (;;) {  // split the heaviest subtree while it is heavy and has children
    auto it = std::max_element(s.task_root.begin(), s.task_root.end(),
                               [&](int32_t a, int32_t b) { return work[a] < work[b]; });
    if (it == s.task_root.end() || s.task_root.size() >= kMaxTasks ||
        work[*it] < kTaskShare * total || children[static_cast<size_t>(*it)].empty()) {
      break;
    }
    const int32_t r = *it;
    s.task_root.erase(it);
    s.top.push_back(r);
    for (int32_t c : children[static_cast<size_t>(r)]) s.task_root.push_back(c);
  }
  std::sort(s.top.begin(), s.top.end());
  std::stable_sort(s.task_root.begin(), s.task_root.end(),
                   [&](int32_t a, int32_t b) { return work[a] > work[b]; });
  s.split_mid.assign(ns, -1);
  auto work_of = [&](int64_t u) {
    const Impl::Update& up = s.upd[static_cast<size_t>(u)];
    return static_cast<double>(s.nrow(up.d) - up.p1) * (up.p2 - up.p1) * s.ncol(up.d);
  };
  for (int32_t t : s.top) {  // two halves of equal update work
    double update_work = 0.0;
    for (int64_t u = s.upd_ptr[t]; u < s.upd_ptr[t + 1]; ++u) update_work += work_of(u);
    if (update_work + static_cast<double>(s.ncol(t)) * s.nrow(t) * s.ncol(t) < kSplitWork) {
      continue;
    }
    int64_t um = s.upd_ptr[t];
    for (double acc = 0.0; um < s.upd_ptr[t + 1] && acc < 0.5 * update_work; ++um) {
      acc += work_of(um);
    }
    s.split_mid[static_cast<size_t>(t)] = um;
  }
  s.top_pos.assign(static_cast<size_t>(s.n), -1);
  s.top_cols.clear();
  for (int32_t t : s.top) {
    for (int32_t c = s.super[t]; c < s.super[t + 1]; ++c) {
      s.top_pos[static_cast<size_t>(c)] = static_cast<int32_t>(s.top_cols.size());
      s.top_cols.push_back(c);
    }
  }
}

// Where each input entry (upper CSC, original indices) goes in the block storage.
bool build_scatter(const SparseMatrix& upper, Impl& s) {
  std::vector<int32_t> iperm(static_cast<size_t>(s.n));
  for (int32_t k = 0; k < s.n; ++k) iperm[static_cast<size_t>(s.perm[static_cast<size_t>(k)])] = k;
  s.dest.resize(static_cast<size_t>(upper.nonZeros()));
  std::vector<int32_t> owner(s.dest.size());
  for (int32_t j = 0; j < s.n; ++j) {
    for (int32_t q = upper.outerIndexPtr()[j]; q < upper.outerIndexPtr()[j + 1]; ++q) {
      const int32_t a = iperm[static_cast<size_t>(upper.innerIndexPtr()[q])];
      const int32_t b = iperm[static_cast<size_t>(j)];
      const int32_t c = std::min(a, b), r = std::max(a, b);
      const int32_t k = s.col_super[static_cast<size_t>(c)];
      const auto first = s.rows.begin() + s.pi[k], last = s.rows.begin() + s.pi[k + 1];
      const auto pos = std::lower_bound(first, last, r);
      if (pos == last || *pos != r) return false;
      s.dest[static_cast<size_t>(q)] =
          s.px[k] + static_cast<int64_t>(c - s.super[k]) * s.nrow(k) + (pos - first);
      owner[static_cast<size_t>(q)] = k;
    }
  }
  s.a_ptr.assign(static_cast<size_t>(s.nsuper) + 1, 0);
  for (int32_t k : owner) ++s.a_ptr[static_cast<size_t>(k) + 1];
  std::partial_sum(s.a_ptr.begin(), s.a_ptr.end(), s.a_ptr.begin());
  s.a_q.resize(owner.size());
  std::vector<int64_t> fill(s.a_ptr.begin(), s.a_ptr.end() - 1);
  for (size_t q = 0; q < owner.size(); ++q) {
    s.a_q[static_cast<size_t>(fill[static_cast<size_t>(owner[q])]++)] = static_cast<int64_t>(q);
  }
  return true;
}

}  // namespace

SupernodalLdl::SupernodalLdl() : impl_(std::make_unique<Impl>()) {}
SupernodalLdl::~SupernodalLdl() = default;
SupernodalLdl::SupernodalLdl(SupernodalLdl&&) noexcept = default;
SupernodalLdl& SupernodalLdl::operator=(SupernodalLdl&&) noexcept = default;

FactorStatus SupernodalLdl::analyze(const SparseMatrix& upper, Ordering ordering) {
  reserve_blas_buffers();  // before the factor's memory (blas_buffers.h)
  Impl& s = *impl_;
  s.have_analysis = s.have_factor = false;
  if (upper.rows() != upper.cols() || !upper.isCompressed()) return FactorStatus::kInvalidInput;
  s.n = static_cast<int32_t>(upper.cols());
  for (int32_t j = 0; j < s.n; ++j) {
    const int32_t q0 = upper.outerIndexPtr()[j], q1 = upper.outerIndexPtr()[j + 1];
    if (q1 == q0 || upper.innerIndexPtr()[q1 - 1] != j) return FactorStatus::kInvalidInput;
  }
  s.outer_orig.assign(upper.outerIndexPtr(), upper.outerIndexPtr() + s.n + 1);
  s.inner_orig.assign(upper.innerIndexPtr(), upper.innerIndexPtr() + upper.nonZeros());
  if (s.n == 0) {  // empty structure; one entry in each pointer array
    const int32_t analyses = s.analyses;
    s = Impl{};
    s.super.assign(1, 0);
    s.pi.assign(1, 0);
    s.px.assign(1, 0);
    s.upd_ptr.assign(1, 0);
    s.a_ptr.assign(1, 0);
    s.outer_orig.assign(1, 0);
    s.have_analysis = true;
    s.analyses = analyses + 1;
    return FactorStatus::kOk;
  }
  auto order = fill_reducing_order(upper, ordering);
  if (!order) return FactorStatus::kFailed;
  if (auto st = cholmod_symbolic(upper, *order, s); st != FactorStatus::kOk) return st;
  if (!build_layout(s) || !build_updates(s) || !build_scatter(upper, s)) {
    return FactorStatus::kFailed;
  }
  build_schedule(s);
  s.x.assign(static_cast<size_t>(s.px[s.nsuper]), 0.0);
  s.d.assign(static_cast<size_t>(s.n), 0.0);
  s.have_analysis = true;
  ++s.analyses;
  return FactorStatus::kOk;
}

bool SupernodalLdl::analyzed() const noexcept { return impl_->have_analysis; }
bool SupernodalLdl::factorized() const noexcept { return impl_->have_factor; }
int32_t SupernodalLdl::size() const noexcept { return impl_->n; }
double SupernodalLdl::factor_nonzeros() const noexcept { return impl_->nnz_l; }
double SupernodalLdl::factor_flops() const noexcept { return impl_->flops; }
int64_t SupernodalLdl::num_negative_pivots() const noexcept { return impl_->negative; }
int32_t SupernodalLdl::num_analyses() const noexcept { return impl_->analyses; }
int32_t SupernodalLdl::num_supernodes() const noexcept { return impl_->nsuper; }
int32_t SupernodalLdl::num_parallel_subtrees() const noexcept {
  return static_cast<int32_t>(impl_->task_root.size());
}
int32_t SupernodalLdl::num_split_supernodes() const noexcept {
  return static_cast<int32_t>(std::count_if(impl_->split_mid.begin(), impl_->split_mid.end(),
                                            [](int64_t v) { return v >= 0; }));
}

}  // namespace bdflat::kernels
