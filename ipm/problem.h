// ipm::Problem: the conic program the solver takes (ECOS/Clarabel form)
//   minimize    1/2 x'Px + q'x
//   subject to  G x + s = h,   s in K = R+^l x Q^{n1} x ... x Q^{nk}
//               A x = b
// Rows of G are ordered: the l nonnegative rows first, then each SOC in turn;
// an SOC block (s0, s1..s_{n-1}) means s0 >= ||s_{1:}||. P holds the upper
// triangle only (may have no nonzeros). No mesh knowledge here.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::ipm {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t>;
// Row-major copy of a matrix: its products with vectors run in parallel (ipm/sparse_products.h).
using RowSparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;
using Vector = Eigen::VectorXd;

struct ConeDims {
  int32_t nonneg = 0;        // l: number of nonnegative-orthant rows
  std::vector<int32_t> soc;  // dimension of each second-order cone (each >= 2)

  [[nodiscard]] int32_t total_rows() const;  // l + sum(soc)
};

struct Problem {
  SparseMatrix P;               // n x n, upper triangle, PSD
  Vector q;                     // n
  SparseMatrix A;               // p x n (p may be 0)
  Vector b;                     // p
  SparseMatrix G;               // m x n
  Vector h;                     // m
  ConeDims cones;               // sum of dims == m
  double objective_offset = 0;  // constant added to the objective (CBF OBJBCOORD)

  [[nodiscard]] int32_t num_variables() const { return static_cast<int32_t>(q.size()); }
  // Dimensions agree, values finite, cone sizes valid. Names the first problem.
  [[nodiscard]] ::bdflat::Status validate() const;
  // True when P, A, G have exactly the same sparsity structure as `other`
  // (the condition for reusing a solver's symbolic analysis).
  [[nodiscard]] bool same_pattern(const Problem& other) const;
};

}  // namespace bdflat::ipm
