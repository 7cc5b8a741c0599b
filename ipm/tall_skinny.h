// Products of tall, skinny dense blocks (n x k, k a few columns: the KKT border of dense
// columns and equality rows). Eigen's GEMM packs both operands for these shapes; one pass
// over the rows reads each operand once and sums in a fixed order (thread-count independent).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace bdflat::ipm {

// Above this many output entries per row (a * b) Eigen's blocked GEMM is used: many
// equality rows make the border wide, and then the packing pays.
inline constexpr Eigen::Index kSkinnyMaxProducts = 16;

// C -= A' B for A (n x a), B (n x b), C (a x b).
inline void subtract_at_b(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::MatrixXd& C) {
  const Eigen::Index n = A.rows(), na = A.cols(), nb = B.cols();
  if (na * nb > kSkinnyMaxProducts) {
    C.noalias() -= A.transpose() * B;
    return;
  }
  std::vector<double> acc(static_cast<size_t>(na * nb), 0.0);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index c = 0; c < nb; ++c) {
      const double b = B(i, c);
      double* col = acc.data() + c * na;
      for (Eigen::Index a = 0; a < na; ++a) col[a] += A(i, a) * b;
    }
  }
  for (Eigen::Index c = 0; c < nb; ++c) {
    for (Eigen::Index a = 0; a < na; ++a) C(a, c) -= acc[static_cast<size_t>(c * na + a)];
  }
}

// Y -= A W for A (n x a), W (a x k), Y (n x k).
inline void subtract_a_w(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, Eigen::MatrixXd& Y) {
  if (A.cols() * W.cols() > kSkinnyMaxProducts) {
    Y.noalias() -= A * W;
    return;
  }
  for (Eigen::Index c = 0; c < W.cols(); ++c) {
    for (Eigen::Index a = 0; a < A.cols(); ++a) Y.col(c) -= W(a, c) * A.col(a);
  }
}

}  // namespace bdflat::ipm
