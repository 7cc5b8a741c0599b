// Test helpers for ipm: problem builders from dense data, seeded random feasible SOCPs,
// and an independent KKT checker (residuals, cone membership, complementarity, gap)
// that uses only Eigen dense algebra on the returned solution.
#pragma once

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ipm/problem.h"
#include "ipm/result.h"
#include "ipm/settings.h"

namespace bdflat::ipm::test {

// Runs the enclosing TEST_CASE once per KKT method (doctest SUBCASEs "kkt cholmod", "kkt mumps"
// and "kkt ldl"); call it once, at the top of the test case, and start from its Settings.
inline Settings kkt_method_subcase() {
  Settings s;
  SUBCASE("kkt cholmod") { s.kkt_method = KktMethod::kNormalCholmod; }
  SUBCASE("kkt mumps") { s.kkt_method = KktMethod::kQuasidefiniteMumps; }
  SUBCASE("kkt ldl") { s.kkt_method = KktMethod::kQuasidefiniteSupernodal; }
  return s;
}

inline SparseMatrix sparse(const Eigen::MatrixXd& M) {
  SparseMatrix S = M.sparseView();
  S.makeCompressed();
  return S;
}

inline SparseMatrix upper(const Eigen::MatrixXd& M) {
  Eigen::MatrixXd U = M.triangularView<Eigen::Upper>();
  return sparse(U);
}

inline Problem make_problem(const Eigen::MatrixXd& P,
                            const Eigen::VectorXd& q,
                            const Eigen::MatrixXd& G,
                            const Eigen::VectorXd& h,
                            ConeDims cones,
                            const Eigen::MatrixXd& A = Eigen::MatrixXd(),
                            const Eigen::VectorXd& b = Eigen::VectorXd()) {
  Problem p;
  const auto n = q.size();
  p.P = P.size() ? upper(P) : SparseMatrix(n, n);
  p.q = q;
  p.G = sparse(G);
  p.h = h;
  p.A = A.size() ? sparse(A) : SparseMatrix(0, n);
  p.b = b.size() ? b : Eigen::VectorXd(0);
  p.cones = std::move(cones);
  return p;
}

// Distance outside K (0 if inside): max over blocks of max(0, -u_i) or ||u1|| - u0.
inline double cone_violation(const ConeDims& K, const Eigen::VectorXd& u) {
  double v = 0.0;
  for (int i = 0; i < K.nonneg; ++i) v = std::max(v, -u[i]);
  int o = K.nonneg;
  for (int d : K.soc) {
    v = std::max(v, u.segment(o + 1, d - 1).norm() - u[o]);
    o += d;
  }
  return v;
}

struct KktReport {
  double pres, dres, eqres, cone_s, cone_z, compl_, gap, pcost, dcost;
};

inline KktReport check_kkt(const Problem& p, const Result& r) {
  const Eigen::MatrixXd P = Eigen::MatrixXd(p.P).selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd G = Eigen::MatrixXd(p.G), A = Eigen::MatrixXd(p.A);
  KktReport k{};
  k.pres = (G * r.x + r.s - p.h).lpNorm<Eigen::Infinity>();
  k.eqres = p.A.rows() ? (A * r.x - p.b).lpNorm<Eigen::Infinity>() : 0.0;
  Eigen::VectorXd dual = P * r.x + p.q + G.transpose() * r.z;
  if (p.A.rows()) dual += A.transpose() * r.y;
  k.dres = dual.lpNorm<Eigen::Infinity>();
  k.cone_s = cone_violation(p.cones, r.s);
  k.cone_z = cone_violation(p.cones, r.z);
  k.compl_ = std::abs(r.s.dot(r.z));
  k.pcost = 0.5 * r.x.dot(P * r.x) + p.q.dot(r.x);
  k.dcost = -0.5 * r.x.dot(P * r.x) - p.h.dot(r.z) - (p.A.rows() ? p.b.dot(r.y) : 0.0);
  k.gap = std::abs(k.pcost - k.dcost);
  return k;
}

// check_kkt(p, r) within tol: primal and dual residuals relative to 1 + |x|∞ + |z|∞, the gap
// relative to 1 + |pcost|. Returns the report for further checks.
inline KktReport check_solved_within(const Problem& p, const Result& r, double tol) {
  const KktReport k = check_kkt(p, r);
  const double scale = 1.0 + r.x.lpNorm<Eigen::Infinity>() + r.z.lpNorm<Eigen::Infinity>();
  CHECK(k.pres <= tol * scale);
  CHECK(k.dres <= tol * scale);
  CHECK(k.gap <= tol * (1.0 + std::abs(k.pcost)));
  return k;
}

// A point of int K: orthant entries in [0.5, 1.5], SOC (||u1|| + margin, u1).
inline Eigen::VectorXd random_interior(const ConeDims& K, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd u(K.total_rows());
  for (int i = 0; i < K.nonneg; ++i) u[i] = 1.0 + 0.5 * U(rng);
  int o = K.nonneg;
  for (int d : K.soc) {
    for (int i = 1; i < d; ++i) u[o + i] = U(rng);
    u[o] = u.segment(o + 1, d - 1).norm() + 0.1 + 0.5 * (1.0 + U(rng));
    o += d;
  }
  return u;
}

// Random feasible, bounded problem: h = G x0 + s0, b = A x0, q = -P x0 - G'z0 - A'y0,
// with s0, z0 in int K. density = fraction of nonzeros in G.
inline Problem random_socp(int n,
                           int l,
                           const std::vector<int>& soc,
                           int p,
                           bool with_P,
                           double density,
                           std::mt19937& rng) {
  ConeDims K{l, soc};
  const int m = K.total_rows();
  std::uniform_real_distribution<double> U(-1.0, 1.0), U01(0.0, 1.0);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      if (U01(rng) < density) G(i, j) = U(rng);
    }
    G(i, i % n) += 1.0;  // no empty row
  }
  for (int j = 0; j < n; ++j) G(j % m, j) += 0.5;  // no empty column
  Eigen::MatrixXd P;
  if (with_P) {
    Eigen::MatrixXd R = Eigen::MatrixXd::NullaryExpr(n / 2 + 1, n, [&]() { return U(rng); });
    P = R.transpose() * R;  // PSD, rank deficient
  }
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&]() { return U(rng); });
  Eigen::VectorXd q = -G.transpose() * random_interior(K, rng);
  if (p > 0) {
    A = Eigen::MatrixXd::NullaryExpr(p, n, [&]() { return U(rng); });
    b = A * x0;
    q -= A.transpose() * Eigen::VectorXd::NullaryExpr(p, [&]() { return U(rng); });
  }
  if (with_P) q -= P * x0;
  const Eigen::VectorXd h = G * x0 + random_interior(K, rng);
  return make_problem(P, q, G, h, K, A, b);
}

}  // namespace bdflat::ipm::test
