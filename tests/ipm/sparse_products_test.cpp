// The one-read sparse products of the KKT solves (ipm/sparse_products.h) against Eigen's dense
// products, for one and several columns, and bit-identical at 1 and 2 threads.
#include "ipm/sparse_products.h"

#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "kernels/parallel_for.h"

namespace bdflat::ipm {
namespace {

SparseMatrix random_sparse(int32_t rows, int32_t cols, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  std::vector<Eigen::Triplet<double, int32_t>> t;
  for (int32_t j = 0; j < cols; ++j) {
    for (int32_t i = 0; i < rows; ++i) {
      if (P(rng) < density) t.emplace_back(i, j, U(rng));
    }
  }
  SparseMatrix A(rows, cols);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

TEST_CASE("ipm.sparse_products.match_dense_products") {
  std::mt19937 rng(77);
  // 9000 rows: more than one block of 4096 (the parallel split).
  const SparseMatrix A = random_sparse(9000, 700, 0.004, rng);
  const RowSparseMatrix Ar = A;
  const Eigen::MatrixXd D = Eigen::MatrixXd(A);
  for (const int32_t k : {1, 2, 3}) {
    const Eigen::MatrixXd X = Eigen::MatrixXd::Random(700, k), T = Eigen::MatrixXd::Random(9000, k);
    Eigen::MatrixXd Y1, Y2;
    {
      kernels::ScopedNumThreads one(1);
      multiply(Ar, X, Y1);
    }
    {
      kernels::ScopedNumThreads two(2);
      multiply(Ar, X, Y2);
    }
    CHECK((Y1 - D * X).norm() <= 1e-12 * (1.0 + (D * X).norm()));
    CHECK(Y1 == Y2);  // bitwise
    // Y += A' T into the top rows of a taller matrix (leading dimension 710).
    Eigen::MatrixXd Z = Eigen::MatrixXd::Random(710, k);
    const Eigen::MatrixXd Z0 = Z;
    add_transpose_product(A, T.data(), T.rows(), k, Z.data(), Z.rows());
    const Eigen::MatrixXd want = Z0.topRows(700) + D.transpose() * T;
    CHECK((Z.topRows(700) - want).norm() <= 1e-12 * (1.0 + want.norm()));
    CHECK(Z.bottomRows(10) == Z0.bottomRows(10));
  }
  const Eigen::VectorXd x = Eigen::VectorXd::Random(700), z = Eigen::VectorXd::Random(9000);
  Eigen::VectorXd y, g;
  multiply(Ar, x, y);
  transpose_multiply(A, z, g);
  CHECK((y - D * x).norm() <= 1e-12 * (1.0 + y.norm()));
  CHECK((g - D.transpose() * z).norm() <= 1e-12 * (1.0 + g.norm()));
}

}  // namespace
}  // namespace bdflat::ipm
