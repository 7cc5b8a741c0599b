// Sparse times dense products of the KKT solves, G X and G' X for a few columns X, that read
// the sparse matrix once for all columns (Eigen's parallel product reads it once per column).
// Rows (G X) or columns (G' X) are split into fixed blocks of equal entry counts, run in parallel;
// each output entry is one sum in index order, so results do not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "ipm/problem.h"
#include "kernels/parallel_for.h"

namespace bdflat::ipm {

namespace detail {

// Y(o, :) (+)= sum over the entries p in [p0, p1) of val[p] X(idx[p], :), for each output o of
// a CSR row / CSC column (outer), k columns.
template <bool Accumulate>
void sparse_dense_rows(const int32_t* outer,
                       const int32_t* inner,
                       const double* val,
                       int64_t nout,
                       const double* X,
                       int64_t ldx,
                       double* Y,
                       int64_t ldy,
                       int64_t k) {
  // Blocks of about kBlockNnz entries each (orthant rows of G have ~12 entries, cone rows ~3:
  // blocks of equal row counts left one thread waiting), found from the pointer array.
  constexpr int64_t kBlockNnz = 32768;
  const int64_t nnz = nout > 0 ? outer[nout] : 0;
  const int64_t blocks = std::max<int64_t>(1, (nnz + kBlockNnz - 1) / kBlockNnz);
  auto start = [&](int64_t b) -> int64_t {
    if (b >= blocks) return nout;
    const int64_t target = b * nnz / blocks;
    return std::lower_bound(outer, outer + nout, target) - outer;
  };
  kernels::parallel_for(
      blocks,
      [&](int64_t b) {
        const int64_t lo = start(b), hi = start(b + 1);
        for (int64_t o = lo; o < hi; ++o) {
          const int32_t p0 = outer[o], p1 = outer[o + 1];
          if (k == 1) {  // the common single column: no column loop around the gather
            double acc = 0.0;
            for (int32_t p = p0; p < p1; ++p) acc += val[p] * X[inner[p]];
            Y[o] = Accumulate ? Y[o] + acc : acc;
            continue;
          }
          for (int64_t c = 0; c < k; ++c) {
            const double* x = X + c * ldx;
            double acc = 0.0;
            for (int32_t p = p0; p < p1; ++p) acc += val[p] * x[inner[p]];
            double& y = Y[c * ldy + o];
            y = Accumulate ? y + acc : acc;
          }
        }
      },
      2);
}

}  // namespace detail

// Y = A X (A row-major m x n, X n x k): Y is resized to m x k.
inline void multiply(const RowSparseMatrix& A, const Eigen::MatrixXd& X, Eigen::MatrixXd& Y) {
  Y.resize(A.rows(), X.cols());
  detail::sparse_dense_rows<false>(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), A.rows(),
                                   X.data(), X.rows(), Y.data(), Y.rows(), X.cols());
}
inline void multiply(const RowSparseMatrix& A, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  y.resize(A.rows());
  detail::sparse_dense_rows<false>(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), A.rows(),
                                   x.data(), x.size(), y.data(), y.size(), 1);
}

// y = A' x (A column-major m x n): y is resized to n.
inline void transpose_multiply(const SparseMatrix& A,
                               const Eigen::VectorXd& x,
                               Eigen::VectorXd& y) {
  y.resize(A.cols());
  detail::sparse_dense_rows<false>(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), A.cols(),
                                   x.data(), x.size(), y.data(), y.size(), 1);
}

// Y(0:n, :) += A' X for A column-major m x n, X m x k (column-major, leading dimension ldx),
// Y with leading dimension ldy.
inline void add_transpose_product(
    const SparseMatrix& A, const double* X, int64_t ldx, int64_t k, double* Y, int64_t ldy) {
  detail::sparse_dense_rows<true>(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(), A.cols(), X,
                                  ldx, Y, ldy, k);
}

}  // namespace bdflat::ipm
