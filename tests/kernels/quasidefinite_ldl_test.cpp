// QuasidefiniteLdl (MUMPS static-pivot LDL'): solutions of seeded random quasidefinite
// systems [[H, B'], [B, -D]] against a dense LU, refactorization with new values of the
// same pattern, multiple right-hand sides, the inertia check (negative pivot count), and
// input checks (pattern change, lower-triangle entries, calls out of order).
#include "kernels/quasidefinite_ldl.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace bdflat::kernels {
namespace {

// Upper triangle of K = [[R'R + 0.5 I, B'], [B, -diag(d)]], n1 + n2 square; `full` = K.
SparseMatrix random_qd(
    int n1, int n2, double density, double scale, std::mt19937& rng, Eigen::MatrixXd* full) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), U01(0.0, 1.0);
  const int n = n1 + n2;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n1, n1), B = Eigen::MatrixXd::Zero(n2, n1);
  for (int i = 0; i < n1; ++i) {
    R(i, i) = 1.0 + U01(rng);
    for (int j = 0; j < n1; ++j) {
      if (U01(rng) < density) R(i, j) = U(rng);
    }
  }
  for (int i = 0; i < n2; ++i) {
    for (int j = 0; j < n1; ++j) {
      if (U01(rng) < 3 * density) B(i, j) = scale * U(rng);
    }
  }
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  K.topLeftCorner(n1, n1) = R.transpose() * R + 0.5 * Eigen::MatrixXd::Identity(n1, n1);
  K.bottomLeftCorner(n2, n1) = B;
  K.topRightCorner(n1, n2) = B.transpose();
  for (int i = 0; i < n2; ++i) K(n1 + i, n1 + i) = -(0.01 + U01(rng));
  *full = K;
  Eigen::MatrixXd Ku = K.triangularView<Eigen::Upper>();
  SparseMatrix S = Ku.sparseView(0.0, 0.0);
  S.makeCompressed();
  return S;
}

TEST_CASE("kernels.qdldl.solve_matches_dense_lu") {
  std::mt19937 rng(7);
  Eigen::MatrixXd K;
  const int n1 = 60, n2 = 25;
  const SparseMatrix S = random_qd(n1, n2, 0.05, 3.0, rng, &K);
  QuasidefiniteLdl f;
  REQUIRE(f.analyze(S) == FactorStatus::kOk);
  CHECK(f.num_analyses() == 1);
  REQUIRE(f.factorize(S, n2) == FactorStatus::kOk);
  CHECK(f.num_negative_pivots() == n2);
  CHECK(f.factor_nonzeros() > 0.0);
  Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(n1 + n2, [&] { return std::sin(rng() * 1e-3); });
  Eigen::VectorXd x;
  REQUIRE(f.solve(b, x) == FactorStatus::kOk);
  const Eigen::VectorXd xd = K.fullPivLu().solve(b);
  CHECK((x - xd).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + xd.lpNorm<Eigen::Infinity>()));
  CHECK((K * x - b).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + b.lpNorm<Eigen::Infinity>()));
  // Several right-hand sides at once equal the single solves.
  Eigen::MatrixXd Bm(n1 + n2, 3), X;
  Bm << b, 2.0 * b, Eigen::VectorXd::Ones(n1 + n2);
  REQUIRE(f.solve(Bm, X) == FactorStatus::kOk);
  CHECK((K * X - Bm).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + Bm.lpNorm<Eigen::Infinity>()));
  CHECK((X.col(0) - x).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  // New values, same pattern: no new analysis.
  SparseMatrix S2 = S;
  Eigen::MatrixXd K2 = K;
  for (int j = 0; j < n1; ++j) {  // scale the H block diagonal up (stays quasidefinite)
    S2.coeffRef(j, j) *= 2.0;
    K2(j, j) *= 2.0;
  }
  REQUIRE(f.factorize(S2, n2) == FactorStatus::kOk);
  REQUIRE(f.solve(b, x) == FactorStatus::kOk);
  CHECK((K2 * x - b).lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + b.lpNorm<Eigen::Infinity>()));
  CHECK(f.num_analyses() == 1);
}

TEST_CASE("kernels.qdldl.inertia_and_input_checks") {
  std::mt19937 rng(3);
  Eigen::MatrixXd K;
  const int n1 = 30, n2 = 10;
  const SparseMatrix S = random_qd(n1, n2, 0.1, 1.0, rng, &K);
  QuasidefiniteLdl f;
  Eigen::VectorXd x;
  CHECK(f.factorize(S, n2) == FactorStatus::kNotAnalyzed);
  CHECK(f.solve(Eigen::VectorXd::Ones(n1 + n2), x) == FactorStatus::kNotAnalyzed);
  REQUIRE(f.analyze(S) == FactorStatus::kOk);
  // Wrong expected inertia: reported, and no solve with that factor.
  CHECK(f.factorize(S, n2 - 1) == FactorStatus::kNotPositiveDefinite);
  CHECK(f.num_negative_pivots() == n2);
  CHECK_FALSE(f.factorized());
  CHECK(f.solve(Eigen::VectorXd::Ones(n1 + n2), x) == FactorStatus::kNotAnalyzed);
  // An indefinite H block (one negative diagonal entry dominating) has more negative pivots.
  SparseMatrix Sbad = S;
  Sbad.coeffRef(0, 0) = -1e3;
  CHECK(f.factorize(Sbad, n2) == FactorStatus::kNotPositiveDefinite);
  CHECK(f.num_negative_pivots() >= n2 + 1);  // Sylvester: -D plus H + B'D^{-1}B's negatives
  // A different pattern and lower-triangle input are rejected.
  SparseMatrix Sd(n1 + n2, n1 + n2);
  Sd.setIdentity();
  Sd.makeCompressed();
  CHECK(f.factorize(Sd, 0) == FactorStatus::kInvalidInput);
  SparseMatrix L = SparseMatrix(S.transpose());
  L.makeCompressed();
  CHECK(f.analyze(L) == FactorStatus::kInvalidInput);
  CHECK_FALSE(f.analyzed());
  CHECK(f.solve(Eigen::VectorXd::Ones(3), x) == FactorStatus::kNotAnalyzed);
  REQUIRE(f.analyze(S) == FactorStatus::kOk);
  REQUIRE(f.factorize(S, n2) == FactorStatus::kOk);
  CHECK(f.solve(Eigen::VectorXd::Ones(3), x) == FactorStatus::kInvalidInput);
}

}  // namespace
}  // namespace bdflat::kernels
