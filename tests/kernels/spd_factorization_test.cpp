// SpdFactorization: factor/solve residuals on seeded random sparse SPD matrices (all
// orderings), refactorization with new values of the same pattern, the diagonal shift,
// not-positive-definite detection with the failing column, and input checks.
#include "kernels/spd_factorization.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace bdflat::kernels {
namespace {

// Full symmetric A = R'R + 0.1 I with sparse random R (n x n), returned with its upper part.
SparseMatrix random_spd(int n, double density, std::mt19937& rng, SparseMatrix* full = nullptr) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), U01(0.0, 1.0);
  std::vector<Eigen::Triplet<double, int32_t>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 1.0 + U01(rng));
    for (int j = 0; j < n; ++j) {
      if (U01(rng) < density) t.emplace_back(i, j, U(rng));
    }
  }
  SparseMatrix R(n, n);
  R.setFromTriplets(t.begin(), t.end());
  SparseMatrix I(n, n);
  I.setIdentity();
  SparseMatrix A = SparseMatrix(R.transpose()) * R + 0.1 * I;
  A.makeCompressed();
  if (full) *full = A;
  SparseMatrix U_ = A.triangularView<Eigen::Upper>();
  U_.makeCompressed();
  return U_;
}

TEST_CASE("kernels.spd.solve_residual_all_orderings") {
  const unsigned seed = 2024;
  INFO("seed " << seed);
  std::mt19937 rng(seed);
  SparseMatrix full;
  const SparseMatrix A = random_spd(300, 0.01, rng, &full);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(300);
  for (Ordering o :
       {Ordering::kAmd, Ordering::kMetis, Ordering::kNesdis, Ordering::kAuto, Ordering::kNatural}) {
    for (bool super : {true, false}) {
      INFO("ordering " << to_string(o) << " supernodal " << super);
      SpdFactorization f(FactorSettings{o, super});
      REQUIRE(f.analyze(A) == FactorStatus::kOk);
      REQUIRE(f.factorize(A) == FactorStatus::kOk);
      Eigen::VectorXd x;
      REQUIRE(f.solve(b, x) == FactorStatus::kOk);
      CHECK((full * x - b).norm() <= 1e-12 * b.norm() * 1e3);
      CHECK(f.factor_nonzeros() >= A.nonZeros());
      Eigen::MatrixXd B = Eigen::MatrixXd::Random(300, 3), X;
      REQUIRE(f.solve(B, X) == FactorStatus::kOk);
      CHECK((full * X - B).norm() <= 1e-9 * B.norm());
    }
  }
}

TEST_CASE("kernels.spd.refactor_same_pattern_and_shift") {
  std::mt19937 rng(7);
  SparseMatrix full;
  SparseMatrix A = random_spd(200, 0.02, rng, &full);
  SpdFactorization f;
  REQUIRE(f.analyze(A) == FactorStatus::kOk);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(200);
  for (int round = 0; round < 3; ++round) {
    // New values, same pattern: scale off-diagonals, grow the diagonal.
    for (int j = 0; j < A.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
        it.valueRef() *= it.row() == j ? 1.5 : 0.9;
    }
    const double beta = 0.25 * round;
    REQUIRE(f.factorize(A, beta) == FactorStatus::kOk);
    Eigen::VectorXd x;
    REQUIRE(f.solve(b, x) == FactorStatus::kOk);
    const Eigen::MatrixXd Af = Eigen::MatrixXd(A).selfadjointView<Eigen::Upper>();
    const Eigen::VectorXd r = Af * x + beta * x - b;
    CHECK(r.norm() <= 1e-10 * b.norm());
  }
  CHECK(f.num_analyses() == 1);
  CHECK(f.num_factorizations() == 3);
}

TEST_CASE("kernels.spd.not_positive_definite_minor") {
  // Tridiagonal (2, -1) with A(k,k) = -5: leading minors 0..k-1 are PD, column k fails.
  const int n = 50, k = 17;
  std::vector<Eigen::Triplet<double, int32_t>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, i == k ? -5.0 : 2.0);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0);
  }
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  SUBCASE("simplicial, natural order: exact column") {
    SpdFactorization f(FactorSettings{Ordering::kNatural, false});
    REQUIRE(f.analyze(A) == FactorStatus::kOk);
    CHECK(f.factorize(A) == FactorStatus::kNotPositiveDefinite);
    CHECK(f.minor() == k);
    CHECK(f.failed_column() == k);
    CHECK_FALSE(f.factorized());
    Eigen::VectorXd x;
    CHECK(f.solve(Eigen::VectorXd::Ones(n), x) == FactorStatus::kNotAnalyzed);
  }
  SUBCASE("supernodal, AMD: detected, minor < n") {
    SpdFactorization f(FactorSettings{Ordering::kAmd, true});
    REQUIRE(f.analyze(A) == FactorStatus::kOk);
    CHECK(f.factorize(A) == FactorStatus::kNotPositiveDefinite);
    CHECK(f.minor() < n);
    // A shift larger than 5 + 4 makes it positive definite again.
    CHECK(f.factorize(A, 10.0) == FactorStatus::kOk);
    CHECK(f.minor() == n);
  }
}

TEST_CASE("kernels.spd.invalid_input") {
  std::mt19937 rng(1);
  const SparseMatrix A = random_spd(30, 0.1, rng);
  SpdFactorization f;
  CHECK(f.factorize(A) == FactorStatus::kNotAnalyzed);
  REQUIRE(f.analyze(A) == FactorStatus::kOk);
  const SparseMatrix other = random_spd(31, 0.1, rng);
  CHECK(f.factorize(other) == FactorStatus::kInvalidInput);
  CHECK(f.factorize(A, -1.0) == FactorStatus::kInvalidInput);
  SparseMatrix rect(3, 4);
  CHECK(f.analyze(rect) == FactorStatus::kInvalidInput);
  CHECK(std::string(to_string(FactorStatus::kNotPositiveDefinite)) == "not positive definite");
}

}  // namespace
}  // namespace bdflat::kernels
