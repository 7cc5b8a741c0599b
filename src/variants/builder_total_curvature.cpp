// The total-curvature rows of the soft V1 subproblem (BuilderSettings::total_curvature_factor;
// ours, not [CLW16]): with free vertices V_f (a boundary, free cone angles),
//   "+": Σ_c (J_c x) − κ u ≤ Σ_c r_c,   "−": −Σ_c (J_c x) − κ u ≤ −Σ_c r_c,
//   κ = factor·max(1, |Σ_c r_c| / ‖r_l‖∞),
// i.e. |Σ_c (r_c − J_c x)| ≤ κ u beside the per-vertex |r_c − J_c x| ≤ u of [§7.2]. The corner
// angles of all faces sum to πF for every metric, so Σ_{v referenced} J_v = 0 and
// Σ_c J_c = −Σ_f J_f: the rows need only the Jacobian rows of the free vertices, nonzero at
// the edges of their faces. x is in solver units, as J (problem_builder.cpp, linearize()).
#include <algorithm>
#include <cmath>

#include "variants/builder_detail.h"
#include "variants/problem_builder.h"

namespace bdflat::variants {

using detail::Triplet;

namespace {

// f(col, k) for each nonzero k of J (|V| x |E|, column-major) in the row of a free vertex
// (referenced, without a curvature row), in column order.
template <class F>
void for_each_free_entry(const mesh::Topology& topo,
                         const std::vector<uint8_t>& constrained,
                         const curvature::SparseMatrix& J,
                         F&& f) {
  for (int32_t col = 0; col < J.outerSize(); ++col) {
    for (int32_t k = J.outerIndexPtr()[col]; k < J.outerIndexPtr()[col + 1]; ++k) {
      const auto v = static_cast<size_t>(J.innerIndexPtr()[k]);
      if (topo.vertex_referenced[v] && constrained[v] == 0) f(col, k);
    }
  }
}

}  // namespace

void ProblemBuilder::add_total_curvature_rows(std::vector<Triplet>* trip,
                                              std::vector<double>* h,
                                              int32_t* row) {
  total_row_ = -1;
  // layout_.u exists only in the soft mode (not hard_curvature).
  const bool soft_v1 = settings_.variant == Variant::kV1 && layout_.u >= 0 && !settings_.min_change;
  if (!soft_v1 || !(settings_.total_curvature_factor > 0.0)) return;
  std::vector<int32_t> cols;  // the edges with a free vertex's entry, each once
  for_each_free_entry(*topo_, input_.constrained, jacobian_->matrix(), [&](int32_t col, int32_t) {
    if (cols.empty() || cols.back() != col) cols.push_back(col);
  });
  if (cols.empty()) return;  // every referenced vertex has a row: Σ_c r_c = 0 (Gauss–Bonnet)
  total_row_ = *row;
  for (const int32_t col : cols) {
    trip->emplace_back(total_row_, col, 1.0);  // placeholders, explicit in the pattern
    trip->emplace_back(total_row_ + 1, col, -1.0);
  }
  trip->emplace_back(total_row_, layout_.u, -1.0);
  trip->emplace_back(total_row_ + 1, layout_.u, -1.0);
  h->insert(h->end(), {0.0, 0.0});
  *row += 2;
}

void ProblemBuilder::map_total_curvature_rows() {
  total_entries_.clear();
  total_u_ = {-1, -1};
  if (total_row_ < 0) return;
  for_each_free_entry(*topo_, input_.constrained, jacobian_->matrix(), [&](int32_t col, int32_t k) {
    total_entries_.push_back({k, detail::find_entry(problem_.G, total_row_, col),
                              detail::find_entry(problem_.G, total_row_ + 1, col)});
  });
  total_u_ = {detail::find_entry(problem_.G, total_row_, layout_.u),
              detail::find_entry(problem_.G, total_row_ + 1, layout_.u)};
}

void ProblemBuilder::write_total_curvature_rows(const Eigen::VectorXd& r, double residual_inf) {
  if (total_row_ < 0) return;
  double* gv = problem_.G.valuePtr();
  for (const TotalEntry& t : total_entries_) gv[t.plus] = gv[t.minus] = 0.0;
  const double* jv = jacobian_->matrix().valuePtr();
  for (const TotalEntry& t : total_entries_) {  // Σ_c J_c = −Σ_f J_f
    gv[t.plus] -= jv[t.k];
    gv[t.minus] += jv[t.k];
  }
  const double sum = r.sum();
  // κ ≥ factor (the sum may be as large as one vertex's bound): with κ = 0 (Σ_c r_c = 0, or a
  // flat e_l) the two rows would force an equality and leave the cone no interior point.
  const double ratio = residual_inf > 0.0 ? std::abs(sum) / residual_inf : 0.0;
  const double kappa = settings_.total_curvature_factor * std::max(1.0, ratio);
  gv[total_u_[0]] = -kappa;
  gv[total_u_[1]] = -kappa;
  problem_.h[total_row_] = sum;
  problem_.h[total_row_ + 1] = -sum;
}

}  // namespace bdflat::variants
