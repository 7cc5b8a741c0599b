// Internal state of SupernodalLdl (kernels/supernodal_ldl.h), shared by the symbolic
// (supernodal_ldl.cpp) and numeric (supernodal_ldl_numeric.cpp) halves. Indices of rows and
// columns are in the permuted (pivot) order unless named orig. Supernode s owns the columns
// [super[s], super[s+1]) and the sorted rows rows[pi[s] .. pi[s+1]) (its own columns first);
// its values are a dense column-major block of nrow(s) x ncol(s) at x[px[s]] (lower part used,
// the diagonal holds D).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/supernodal_ldl.h"

namespace bdflat::kernels {

// Panel width of the dense LDL' of a supernode (numeric) and of its workspace (analysis).
inline constexpr int32_t kPanel = 64;

struct SupernodalLdl::Impl {
  // One update of a target supernode by descendant d: the rows of d at positions [p1, p2) of
  // its row list fall in the target's columns; rows [p1, nrow(d)) receive the update.
  struct Update {
    int32_t d, p1, p2;
  };

  int32_t n = 0, nsuper = 0, analyses = 0;
  bool have_analysis = false, have_factor = false;
  int64_t negative = 0;
  double nnz_l = 0.0, flops = 0.0;
  std::vector<int32_t> super, col_super, rows, perm;
  std::vector<int64_t> pi, px;
  std::vector<int64_t> dest;        // input nonzero q (upper CSC order) -> position in x
  std::vector<int64_t> a_ptr, a_q;  // input nonzeros of supernode t: a_q[a_ptr[t] .. a_ptr[t+1])
  std::vector<int32_t> outer_orig;  // analyzed pattern (column pointers and rows)
  std::vector<int32_t> inner_orig;
  std::vector<int64_t> upd_ptr;  // updates of target t: upd[upd_ptr[t] .. upd_ptr[t+1])
  std::vector<Update> upd;
  std::vector<int32_t> first_desc;  // subtree of s = supernodes [first_desc[s], s] (postorder)
  std::vector<int32_t> task_root;   // roots of the subtrees factored in parallel
  std::vector<int32_t> top;         // the other supernodes, ascending (factored serially)
  std::vector<int32_t> top_pos;     // column -> index among the top supernodes' columns, or -1
  std::vector<int32_t> top_cols;    // index -> column (inverse of top_pos)
  // Top supernode t is factored on two threads when split_mid[t] >= 0: its updates
  // [upd_ptr[t], split_mid[t]) and [split_mid[t], upd_ptr[t+1]) go to two blocks (numeric.cpp).
  std::vector<int64_t> split_mid;
  std::vector<double> x, d;      // factor values and the pivots D (permuted order)
  int64_t max_c = 0, max_w = 0;  // workspace sizes of one update / trailing update

  [[nodiscard]] int32_t ncol(int32_t s) const { return super[s + 1] - super[s]; }
  [[nodiscard]] int32_t nrow(int32_t s) const { return static_cast<int32_t>(pi[s + 1] - pi[s]); }
};

}  // namespace bdflat::kernels
