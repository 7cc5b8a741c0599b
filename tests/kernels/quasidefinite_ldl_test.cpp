// The static-pivot LDL' factorizations of quasidefinite matrices, QuasidefiniteLdl (MUMPS) and
// SupernodalLdl (ours, on CHOLMOD's symbolic analysis), through the same tests: solutions of
// seeded random quasidefinite systems [[H, B'], [B, -D]] against a dense LU, refactorization
// with new values of the same pattern, multiple right-hand sides, the inertia check (negative
// pivot count), and input checks (pattern change, lower-triangle entries, calls out of order).
// SupernodalLdl alone: a mesh-sized system with parallel subtrees, bit-identical at 1 and 2
// threads and equal to MUMPS's solution.
#include "kernels/quasidefinite_ldl.h"

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "kernels/parallel_for.h"
#include "kernels/supernodal_ldl.h"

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

TEST_CASE_TEMPLATE("kernels.qdldl.solve_matches_dense_lu", Ldl, QuasidefiniteLdl, SupernodalLdl) {
  std::mt19937 rng(7);
  Eigen::MatrixXd K;
  const int n1 = 60, n2 = 25;
  const SparseMatrix S = random_qd(n1, n2, 0.05, 3.0, rng, &K);
  Ldl f;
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

TEST_CASE_TEMPLATE("kernels.qdldl.inertia_and_input_checks", Ldl, QuasidefiniteLdl, SupernodalLdl) {
  std::mt19937 rng(3);
  Eigen::MatrixXd K;
  const int n1 = 30, n2 = 10;
  const SparseMatrix S = random_qd(n1, n2, 0.1, 1.0, rng, &K);
  Ldl f;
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

// Upper triangle of a g x g grid quasidefinite matrix: H = 5-point Laplacian + 0.5 I on the
// nodes, one unreduced row per cell coupling its 4 corners (weights in [0.5, 1.5)), -D on them.
SparseMatrix grid_qd(int g, std::mt19937& rng, int* negatives) {
  std::uniform_real_distribution<double> U(0.5, 1.5);
  const int n1 = g * g, n2 = (g - 1) * (g - 1);
  std::vector<Eigen::Triplet<double>> t;
  auto id = [g](int i, int j) { return i * g + j; };
  for (int i = 0; i < g; ++i) {
    for (int j = 0; j < g; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.5);
      if (j + 1 < g) t.emplace_back(id(i, j), id(i, j + 1), -1.0);
      if (i + 1 < g) t.emplace_back(id(i, j), id(i + 1, j), -1.0);
    }
  }
  for (int i = 0; i + 1 < g; ++i) {
    for (int j = 0; j + 1 < g; ++j) {
      const int r = n1 + i * (g - 1) + j;
      for (int c : {id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)}) {
        t.emplace_back(c, r, U(rng));
      }
      t.emplace_back(r, r, -U(rng));
    }
  }
  SparseMatrix S(n1 + n2, n1 + n2);
  S.setFromTriplets(t.begin(), t.end());
  S.makeCompressed();
  *negatives = n2;
  return S;
}

TEST_CASE("kernels.supernodal_ldl.grid_parallel_subtrees_bitwise_across_threads_match_mumps") {
  std::mt19937 rng(11);
  int neg = 0;
  const SparseMatrix S = grid_qd(110, rng, &neg);
  const auto n = S.rows();
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) b[i] = std::cos(0.37 * static_cast<double>(i));
  Eigen::VectorXd x1, x2, xm;
  SupernodalLdl f;
  REQUIRE(f.analyze(S) == FactorStatus::kOk);
  CHECK(f.num_supernodes() > 100);
  CHECK(f.num_parallel_subtrees() > 1);  // the schedule really splits the tree
  CHECK(f.num_split_supernodes() > 0);   // and factors the top's largest fronts on two threads
  {
    ScopedNumThreads one(1);
    REQUIRE(f.factorize(S, neg) == FactorStatus::kOk);
    REQUIRE(f.solve(b, x1) == FactorStatus::kOk);
  }
  {
    ScopedNumThreads two(2);
    REQUIRE(f.factorize(S, neg) == FactorStatus::kOk);
    REQUIRE(f.solve(b, x2) == FactorStatus::kOk);
  }
  CHECK(f.num_negative_pivots() == neg);
  CHECK((x1.array() == x2.array()).all());  // bit-identical whatever the thread count
  const Eigen::VectorXd r = S.selfadjointView<Eigen::Upper>() * x1 - b;
  CHECK(r.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + b.lpNorm<Eigen::Infinity>()));
  QuasidefiniteLdl m;
  REQUIRE(m.analyze(S) == FactorStatus::kOk);
  REQUIRE(m.factorize(S, neg) == FactorStatus::kOk);
  REQUIRE(m.solve(b, xm) == FactorStatus::kOk);
  CHECK((x1 - xm).lpNorm<Eigen::Infinity>() <= 1e-11 * (1.0 + xm.lpNorm<Eigen::Infinity>()));
  // A pivot of the wrong sign in H (a node's diagonal made strongly negative) is caught.
  SparseMatrix Sbad = S;
  Sbad.coeffRef(n / 3, n / 3) = -50.0;
  CHECK(f.factorize(Sbad, neg) == FactorStatus::kNotPositiveDefinite);
  CHECK_FALSE(f.factorized());
}

// The half solves: solve_upper(solve_lower(B)) is solve(B) bit for bit, and the bordered
// identity B' A^{-1} F = (L^{-1}PB)' D^{-1} (L^{-1}PF) holds against the full solve.
TEST_CASE("kernels.supernodal_ldl.half_solves_compose_to_solve") {
  std::mt19937 rng(5);
  int neg = 0;
  const SparseMatrix S = grid_qd(40, rng, &neg);
  const auto n = S.rows();
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, 2, [&]() { return U(rng); });
  const Eigen::MatrixXd F = Eigen::MatrixXd::NullaryExpr(n, 3, [&]() { return U(rng); });
  SupernodalLdl f;
  REQUIRE(f.analyze(S) == FactorStatus::kOk);
  Eigen::MatrixXd Y, X;
  CHECK(f.solve_lower(F, Y) == FactorStatus::kNotAnalyzed);  // no factor yet
  REQUIRE(f.factorize(S, neg) == FactorStatus::kOk);
  Eigen::MatrixXd Xf;
  REQUIRE(f.solve(F, Xf) == FactorStatus::kOk);
  REQUIRE(f.solve_lower(F, Y) == FactorStatus::kOk);
  Eigen::MatrixXd Yf = Y;
  REQUIRE(f.solve_upper(Y, X) == FactorStatus::kOk);
  CHECK((X.array() == Xf.array()).all());
  Eigen::MatrixXd V;
  REQUIRE(f.solve_lower(B, V) == FactorStatus::kOk);
  f.apply_inverse_pivots(Yf);
  const Eigen::MatrixXd half = V.transpose() * Yf, full = B.transpose() * Xf;
  CHECK((half - full).lpNorm<Eigen::Infinity>() <= 1e-11 * (1.0 + full.lpNorm<Eigen::Infinity>()));
  CHECK(f.solve_lower(Eigen::MatrixXd::Zero(n + 1, 1), Y) == FactorStatus::kInvalidInput);
}

}  // namespace
}  // namespace bdflat::kernels
