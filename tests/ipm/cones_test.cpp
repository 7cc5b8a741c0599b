// Cone algebra and NT scaling identities on seeded random interior points:
// W z = W^{-1} s = lambda, W W^{-1} = I, W^2 z = s, lambda o (lambda \ v) = v, the one-pass
// W^2 and W^{-2} against W W and W^{-1} W^{-1}, and the closed-form step to the boundary
// against bisection; the spectral correction of the centrality correctors against the
// eigenvalues of the arrow matrix Arw(v) = [[v0, v1'], [v1, v0 I]] (extreme eigenvalues
// v0 -+ ||v1||, the Jordan spectrum); the fused one-pass kernels against their compositions.
#include "ipm/cones.h"

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

TEST_CASE("ipm.soc.nt_scaling_identity") {
  const unsigned seed = 12345;
  std::mt19937 rng(seed);
  INFO("seed " << seed);
  const ConeDims dims{3, {3, 2, 5, 3, 7}};
  const ConeSet K(dims);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd s = test::random_interior(dims, rng), z = test::random_interior(dims, rng);
    if (trial % 2) s *= 1e-3;  // very different scales of s and z
    NtScaling W;
    REQUIRE(W.compute(K, s, z));
    Eigen::VectorXd wz, wis, w2z, back;
    W.apply_w(K, z, wz);
    W.apply_winv(K, s, wis);
    W.apply_w2(K, z, w2z);
    CHECK((wz - W.lambda).norm() <= 1e-12 * (1 + W.lambda.norm()));
    CHECK((wis - W.lambda).norm() <= 1e-12 * (1 + W.lambda.norm()));
    CHECK((w2z - s).norm() <= 1e-12 * (1 + s.norm()));
    W.apply_winv(K, wz, back);
    CHECK((back - z).norm() <= 1e-12 * (1 + z.norm()));
    CHECK(K.min_margin(W.lambda) > 0.0);
    Eigen::VectorXd v = Eigen::VectorXd::Random(K.rows()), u, vv;
    K.inverse_product(W.lambda, v, u);
    K.product(W.lambda, u, vv);
    CHECK((vv - v).norm() <= 1e-10 * (1 + v.norm()));
    // The one-pass W^2 = eta^2 (2 wb wb' - J) and W^{-2} against W and W^{-1} applied twice.
    Eigen::VectorXd once, twice, fused;
    W.apply_w(K, v, once);
    W.apply_w(K, once, twice);
    W.apply_w2(K, v, fused);
    CHECK((fused - twice).norm() <= 1e-12 * (1 + twice.norm()));
    W.apply_winv(K, v, once);
    W.apply_winv(K, once, twice);
    W.apply_winv2(K, v, fused);
    CHECK((fused - twice).norm() <= 1e-12 * (1 + twice.norm()));
  }
}

// The one-pass kernels of the KKT solves and directions (W2Operands, apply_ds,
// scaled_product) against the same algebra composed from the separate operations.
TEST_CASE("ipm.soc.fused_passes_match_their_compositions") {
  std::mt19937 rng(2024);
  const ConeDims dims{3, {3, 2, 5, 3, 7}};  // the size-3 fast path and general sizes
  const ConeSet K(dims);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd s = test::random_interior(dims, rng),
                          z = test::random_interior(dims, rng);
    NtScaling W;
    REQUIRE(W.compute(K, s, z));
    const Eigen::Index m = K.rows();
    const Eigen::VectorXd v = Eigen::VectorXd::Random(m), u = Eigen::VectorXd::Random(m),
                          a = Eigen::VectorXd::Random(m), b = Eigen::VectorXd::Random(m);
    auto close = [](const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
      return (x - y).norm() <= 1e-13 * (1.0 + y.norm());
    };
    Eigen::VectorXd want, tmp, got(m);
    // W^{-2} (v - u) and W^2 v + (a - b).
    W.apply_winv2(K, Eigen::VectorXd(v - u), want);
    W.apply_winv2(K, W2Operands{v.data(), u.data(), nullptr, nullptr, got.data()});
    CHECK(close(got, want));
    W.apply_w2(K, v, tmp);
    want = (a - b) + tmp;
    W.apply_w2(K, W2Operands{v.data(), nullptr, a.data(), b.data(), got.data()});
    CHECK(close(got, want));
    W.apply_w2(K, W2Operands{v.data(), nullptr, a.data(), nullptr, got.data()});
    CHECK(close(got, a + tmp));
    // ds = -W (W v + t).
    W.apply_w(K, v, tmp);
    tmp += u;
    W.apply_w(K, tmp, want);
    W.apply_ds(K, v, u, got);
    CHECK(close(got, -want));
    // (W^{-1} ds) o (W dz) and (lambda + a W^{-1} ds) o (lambda + a W dz).
    Eigen::VectorXd ws, wz;
    W.apply_winv(K, v, ws);
    W.apply_w(K, u, wz);
    K.product(ws, wz, want);
    W.scaled_product(K, false, 1.0, v, u, got);
    CHECK(close(got, want));
    const double step = 0.37;
    K.product(Eigen::VectorXd(W.lambda + step * ws), Eigen::VectorXd(W.lambda + step * wz), want);
    W.scaled_product(K, true, step, v, u, got);
    CHECK(close(got, want));
  }
}

TEST_CASE("ipm.soc.max_step_matches_bisection") {
  std::mt19937 rng(7);
  const ConeDims dims{2, {3, 4}};
  const ConeSet K(dims);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd u = test::random_interior(dims, rng);
    Eigen::VectorXd d = Eigen::VectorXd::Random(K.rows()) * 3.0;
    const double a = K.max_step(u, d, 1e6);
    if (a >= 1e6) {
      CHECK(K.min_margin(u + 1e6 * d) >= -1e-6);
      continue;
    }
    CHECK(K.min_margin(u + 0.999999 * a * d) > -1e-12);
    CHECK(test::cone_violation(dims, u + 1.000001 * a * d) > 0.0);
  }
}

TEST_CASE("ipm.soc.spectral_correction_matches_arrow_eigenvalues") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  const ConeDims dims{4, {3, 5, 3, 2}};
  const ConeSet K(dims);
  const double lo = 0.1, hi = 1.0;
  // The move of one eigenvalue: into [lo, hi], but by at most -hi from above.
  auto target = [&](double l) { return l + std::max(std::clamp(l, lo, hi) - l, -hi); };
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd v(K.rows());
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = U(rng);
    if (trial == 0) {  // spectrum {0.5} or {0.5 -+ 0.2}, inside the band: no correction
      v.setZero();
      K.add_identity(v, 0.5);
      v[K.soc_offset(1) + 2] = 0.2;
    }
    Eigen::VectorXd d;
    K.spectral_correction(v, lo, hi, d);
    const Eigen::VectorXd t = v + d;
    for (int i = 0; i < K.nonneg(); ++i) CHECK(t[i] == doctest::Approx(target(v[i])));
    for (int k = 0; k < K.num_soc(); ++k) {
      const int o = K.soc_offset(k), n = K.soc_dim(k);
      auto extreme = [&](const Eigen::VectorXd& u) {
        Eigen::MatrixXd arw = u[o] * Eigen::MatrixXd::Identity(n, n);
        arw.row(0).tail(n - 1) = u.segment(o + 1, n - 1).transpose();
        arw.col(0).tail(n - 1) = u.segment(o + 1, n - 1);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(arw);
        return std::pair{es.eigenvalues()[0], es.eigenvalues()[n - 1]};
      };
      const auto [vmin, vmax] = extreme(v);
      const auto [tmin, tmax] = extreme(t);
      const double a = target(vmin), b = target(vmax);
      CHECK(tmin == doctest::Approx(std::min(a, b)).epsilon(1e-12));
      CHECK(tmax == doctest::Approx(std::max(a, b)).epsilon(1e-12));
      // Same Jordan frame: the tail of t is parallel to the tail of v.
      const Eigen::VectorXd v1 = v.segment(o + 1, n - 1), t1 = t.segment(o + 1, n - 1);
      CHECK(std::abs(std::abs(t1.dot(v1)) - t1.norm() * v1.norm()) <=
            1e-12 * (1 + v1.squaredNorm()));
    }
    if (trial == 0) CHECK(d.norm() == 0.0);
  }
}

}  // namespace
}  // namespace bdflat::ipm
