// Fixed-pattern sparse assembly: many per-block contributions are summed into the
// value array of a matrix whose pattern never changes. The map (contribution k ->
// value position t) is inverted once into a CSR list per position; gather() then sums
// each position's contributions in increasing k, in parallel over positions, so the
// values are bit-identical at any thread count (no atomics, no races).
#pragma once

#include <Eigen/SparseCore>
#include <cstdint>
#include <utility>
#include <vector>

namespace bdflat::kernels {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t>;

class GatherMap {
 public:
  GatherMap() = default;
  // target[k] in [0, num_values) is the value position contribution k adds to.
  GatherMap(const std::vector<int64_t>& target, int64_t num_values);

  // values[t] = sum over k with target[k] == t of contrib[k] (in increasing k); positions
  // without contributions are set to 0. contrib.size() == num_contributions().
  void gather(const double* contrib, double* values) const;

  [[nodiscard]] int64_t num_contributions() const noexcept { return num_contributions_; }
  [[nodiscard]] int64_t num_values() const noexcept {
    return static_cast<int64_t>(ptr_.size()) - 1;
  }

 private:
  std::vector<int64_t> ptr_{0};  // CSR row pointer over value positions
  std::vector<int64_t> idx_;     // contribution indices, increasing within a position
  int64_t num_contributions_ = 0;
};

// Upper-triangular CSC pattern (values 0) of size n from (row, col) pairs with row <= col
// (duplicates allowed; the diagonal is always included).
SparseMatrix upper_pattern(int32_t n, const std::vector<std::pair<int32_t, int32_t>>& entries);

// Position of (row, col) in the value array of compressed M, or -1 if not stored.
int64_t value_position(const SparseMatrix& M, int32_t row, int32_t col);

}  // namespace bdflat::kernels
