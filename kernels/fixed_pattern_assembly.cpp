// Fixed-pattern assembly maps; see fixed_pattern_assembly.h.
#include "kernels/fixed_pattern_assembly.h"

#include <algorithm>

#include "kernels/parallel_for.h"

namespace bdflat::kernels {

GatherMap::GatherMap(const std::vector<int64_t>& target, int64_t num_values)
    : ptr_(static_cast<size_t>(num_values) + 1, 0),
      idx_(target.size()),
      num_contributions_(static_cast<int64_t>(target.size())) {
  for (int64_t t : target) ++ptr_[static_cast<size_t>(t) + 1];
  for (size_t t = 0; t < static_cast<size_t>(num_values); ++t) ptr_[t + 1] += ptr_[t];
  std::vector<int64_t> next(ptr_.begin(), ptr_.end() - 1);
  for (size_t k = 0; k < target.size(); ++k) {
    idx_[static_cast<size_t>(next[static_cast<size_t>(target[k])]++)] = static_cast<int64_t>(k);
  }
}

void GatherMap::gather(const double* contrib, double* values) const {
  const int64_t nv = num_values();
  parallel_for(nv, [&](int64_t t) {
    double acc = 0.0;
    for (int64_t q = ptr_[static_cast<size_t>(t)]; q < ptr_[static_cast<size_t>(t) + 1]; ++q) {
      acc += contrib[idx_[static_cast<size_t>(q)]];
    }
    values[t] = acc;
  });
}

SparseMatrix upper_pattern(int32_t n, const std::vector<std::pair<int32_t, int32_t>>& entries) {
  // Bucket by column, sort, unique: O(nnz log) without Eigen's triplet summation.
  std::vector<int32_t> count(static_cast<size_t>(n) + 1, 0);
  for (const auto& [r, c] : entries) ++count[static_cast<size_t>(c) + 1];
  for (int32_t j = 0; j < n; ++j) ++count[static_cast<size_t>(j) + 1];  // diagonal
  for (int32_t j = 0; j < n; ++j)
    count[static_cast<size_t>(j) + 1] += count[static_cast<size_t>(j)];
  std::vector<int32_t> rows(static_cast<size_t>(count[static_cast<size_t>(n)]));
  std::vector<int32_t> next(count.begin(), count.end() - 1);
  for (const auto& [r, c] : entries) rows[static_cast<size_t>(next[static_cast<size_t>(c)]++)] = r;
  for (int32_t j = 0; j < n; ++j) rows[static_cast<size_t>(next[static_cast<size_t>(j)]++)] = j;
  SparseMatrix M(n, n);
  std::vector<int32_t> outer(static_cast<size_t>(n) + 1, 0);
  std::vector<int32_t> inner;
  inner.reserve(rows.size());
  for (int32_t j = 0; j < n; ++j) {
    auto b = rows.begin() + count[static_cast<size_t>(j)],
         e = rows.begin() + count[static_cast<size_t>(j) + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    inner.insert(inner.end(), b, e);
    outer[static_cast<size_t>(j) + 1] = static_cast<int32_t>(inner.size());
  }
  M.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), M.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), M.innerIndexPtr());
  std::fill(M.valuePtr(), M.valuePtr() + inner.size(), 0.0);
  return M;
}

int64_t value_position(const SparseMatrix& M, int32_t row, int32_t col) {
  const int32_t* b = M.innerIndexPtr() + M.outerIndexPtr()[col];
  const int32_t* e = M.innerIndexPtr() + M.outerIndexPtr()[col + 1];
  const int32_t* it = std::lower_bound(b, e, row);
  if (it == e || *it != row) return -1;
  return static_cast<int64_t>(it - M.innerIndexPtr());
}

}  // namespace bdflat::kernels
