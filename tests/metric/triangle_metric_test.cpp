// Tests for metric/triangle_metric.h against an independent computation: the explicit
// 2x2 Jacobian of a planar affine map, its SVD (Eigen::JacobiSVD) and its metric tensor
// in the documented chart; slivers use dyadic data so the inputs are exact.
#include "metric/triangle_metric.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "metric/metric_test_support.h"

namespace bdflat::metric {
namespace {

using testing::P2;
using testing::rel_err;
using testing::Tri2;

// Compares every distortion measure of (p, J p) with the reference, relative tolerance tol
// (A, η, σa² relative to σa²; σb, K, τ, β relative to themselves).
void check_against_svd(const Tri2& p, const Eigen::Matrix2d& J, double tol) {
  const Tri2 q = testing::apply(J, p);
  const Sq3 l0 = testing::squared_lengths(p);
  const Sq3 l1 = testing::squared_lengths(q);
  const testing::Reference r = testing::reference(J, p);
  const Distortion d = distortion(l0, l1);
  const double sa2 = r.sigma_a * r.sigma_a, sb2 = r.sigma_b * r.sigma_b;
  CAPTURE(l0[0]);
  CAPTURE(l0[1]);
  CAPTURE(l0[2]);
  REQUIRE(d.valid);
  CHECK(rel_err(d.A, r.A, sa2) < tol);
  CHECK(rel_err(d.re, r.re, sa2) < tol);
  CHECK(rel_err(d.im, r.im, sa2) < tol);
  CHECK(rel_err(d.eta_abs, std::hypot(r.re, r.im), sa2) < tol);
  CHECK(rel_err(d.sigma_a, r.sigma_a, r.sigma_a) < tol);
  CHECK(rel_err(d.sigma_b, r.sigma_b, r.sigma_b) < tol);
  CHECK(rel_err(d.sigma_a_sq, sa2, sa2) < tol);
  CHECK(rel_err(d.sigma_b_sq, sb2, sb2) < tol);
  CHECK(rel_err(d.K, r.sigma_a / r.sigma_b, r.sigma_a / r.sigma_b) < tol);
  const double k_ref = (r.sigma_a - r.sigma_b) / (r.sigma_a + r.sigma_b);
  CHECK(std::abs(d.k - k_ref) < tol);
  const double tau_ref = std::max(sa2, 1.0 / sb2);
  CHECK(rel_err(d.tau, tau_ref, tau_ref) < tol);
  const double beta_ref = sa2 + 1.0 / sb2;
  CHECK(rel_err(d.beta, beta_ref, beta_ref) < tol);
  // E_GL = ‖JᵀJ − I‖²_F computed directly from J.
  const double egl_ref = (J.transpose() * J - Eigen::Matrix2d::Identity()).squaredNorm();
  CHECK(std::abs(d.e_gl - egl_ref) < tol * std::max(1.0, sa2 * sa2));
  CHECK(rel_err(d.det, J.determinant() * J.determinant(), sa2 * sb2) < tol);
}

TEST_CASE("metric.triangle.svd_random") {
  const unsigned seed = 20261212u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    CAPTURE(trial);
    const Tri2 p = testing::random_triangle(rng, 0.2);
    const Eigen::Matrix2d J = testing::random_map(rng, 30.0);
    check_against_svd(p, J, 1e-10);
  }
}

TEST_CASE("metric.triangle.svd_slivers_exact_inputs") {
  // Dyadic slivers (0,0), (3/4,0), (m/32, 2^-e) with angles down to ~2^-21 rad = 3e-5
  // degrees: caps (two tiny angles) for m != 24, needles (one tiny angle) for m = 24,
  // each corner labelling in turn. All inputs and images are exact in double, so any
  // difference from the SVD is the implementation's rounding (plain dot products of the
  // normalized coefficients lose ~1/sin²(min angle) and fail this test).
  const unsigned seed = 7u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> um(1, 40);
  for (int e = 6; e <= 21; e += 3) {
    const double y = std::ldexp(1.0, -e);
    for (int shape = 0; shape < 12; ++shape) {
      const int m = shape == 0 ? 24 : um(rng);
      const Tri2 base{P2(m / 32.0, y), P2(0.0, 0.0), P2(0.75, 0.0)};
      for (int rot = 0; rot < 3; ++rot) {
        const Tri2 p{base[rot], base[(rot + 1) % 3], base[(rot + 2) % 3]};
        REQUIRE(testing::signed_area(p) > 0);
        for (int trial = 0; trial < 10; ++trial) {
          CAPTURE(e);
          CAPTURE(m);
          CAPTURE(rot);
          const Eigen::Matrix2d J = testing::random_dyadic_map(rng, 10.0);
          check_against_svd(p, J, 1e-10);
        }
      }
    }
  }
}

TEST_CASE("metric.triangle.identity_and_scaling") {
  std::mt19937 rng(11u);
  for (int trial = 0; trial < 200; ++trial) {
    const Sq3 l0 = testing::squared_lengths(testing::random_triangle(rng, 0.05));
    const Distortion d = distortion(l0, l0);
    CHECK(d.A == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(std::abs(d.re) < 1e-14);
    CHECK(std::abs(d.im) < 1e-14);
    CHECK(d.K == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(d.e_gl < 1e-26);
    // Invariance under scaling both metrics by the same factor; A, η scale with l1 alone.
    const Sq3 l1 = testing::squared_lengths(
        testing::apply(testing::random_map(rng, 10.0), testing::random_triangle(rng, 0.05)));
    const double c = std::exp(std::uniform_real_distribution<double>(-5, 5)(rng));
    const Sq3 l0c{c * l0[0], c * l0[1], c * l0[2]};
    const Sq3 l1c{c * l1[0], c * l1[1], c * l1[2]};
    if (!is_valid_triangle(l1)) continue;
    const Distortion a = distortion(l0, l1), b = distortion(l0c, l1c);
    CHECK(b.sigma_a == doctest::Approx(a.sigma_a).epsilon(1e-12));
    CHECK(b.sigma_b == doctest::Approx(a.sigma_b).epsilon(1e-12));
    CHECK(b.K == doctest::Approx(a.K).epsilon(1e-12));
    CHECK(b.eta_abs == doctest::Approx(a.eta_abs).epsilon(1e-12));
    const Distortion s = distortion(l0, l1c);
    CHECK(s.A == doctest::Approx(c * a.A).epsilon(1e-12));
    CHECK(s.eta_abs == doctest::Approx(c * a.eta_abs).epsilon(1e-12));
  }
}

TEST_CASE("metric.triangle.linear_map_matches_coords_and_symmetric_eta") {
  std::mt19937 rng(5u);
  for (int trial = 0; trial < 500; ++trial) {
    const Tri2 p = testing::random_triangle(rng, 0.2);
    const Sq3 l0 = testing::squared_lengths(p);
    const Sq3 l1 = testing::squared_lengths(testing::apply(testing::random_map(rng, 20.0), p));
    const LinearMetricMap m = linear_metric_map(l0);
    const MetricCoords c = metric_coords(m, l1);
    const double scale = c.A + 2 * c.eta_abs();
    // The plain coefficient vectors the SOCP builders use give the same values.
    CHECK(rel_err(dot3(m.A, l1), c.A, scale) < 1e-12);
    CHECK(rel_err(dot3(m.re, l1), c.re, scale) < 1e-12);
    CHECK(rel_err(dot3(m.im, l1), c.im, scale) < 1e-12);
    // App. A written verbatim.
    const double a0 = l0[0], b0 = l0[1], c0 = l0[2];
    const double t2 = 2 * a0 * b0 + 2 * a0 * c0 + 2 * b0 * c0 - a0 * a0 - b0 * b0 - c0 * c0;
    CHECK(rel_err(t_squared(l0), t2, t2) < 1e-12);
    const double re_app = (a0 * b0 + a0 * c0 - (b0 - c0) * (b0 - c0)) / (2 * a0 * t2) * l1[0] +
                          (-a0 + b0 - c0) / (2 * t2) * l1[1] + (-a0 - b0 + c0) / (2 * t2) * l1[2];
    const double im_app = (b0 - c0) / (2 * a0 * std::sqrt(t2)) * l1[0] -
                          l1[1] / (2 * std::sqrt(t2)) + l1[2] / (2 * std::sqrt(t2));
    CHECK(rel_err(c.re, re_app, scale) < 1e-11);
    CHECK(rel_err(c.im, im_app, scale) < 1e-11);
    // Symmetric |η|² of §4.3 = Re² + Im².
    const double e2 = eta_abs_sq_symmetric(l0, l1);
    CHECK(rel_err(e2, c.re * c.re + c.im * c.im, scale * scale) < 1e-11);
  }
}

TEST_CASE("metric.triangle.cone_forms") {
  // s = h − G l1; s0 − ‖(s1, s2)‖ must equal the slack of the bound exactly:
  //   Ca − σa²,  σb² − Cb,  (CK σb² − σa²)/(CK + 1).
  std::mt19937 rng(3u);
  for (int trial = 0; trial < 500; ++trial) {
    const Tri2 p = testing::random_triangle(rng, 0.2);
    const Sq3 l0 = testing::squared_lengths(p);
    const Sq3 l1 = testing::squared_lengths(testing::apply(testing::random_map(rng, 20.0), p));
    const LinearMetricMap m = linear_metric_map(l0);
    const Distortion d = distortion(m, l1);
    auto slack = [&](const ConeRows& c) {
      Vec3d s;
      for (int r = 0; r < 3; ++r) s[r] = c.h[r] - dot3(c.G[r], l1);
      CHECK(rel_err(s[1] * s[1] + s[2] * s[2], 4 * d.eta_abs * d.eta_abs,
                    d.sigma_a_sq * d.sigma_a_sq) < 1e-11);
      return s[0] - std::hypot(s[1], s[2]);
    };
    const double Ca = 4.0, Cb = 0.25, CK = 9.0;
    const double tol = 1e-11 * d.sigma_a_sq;
    CHECK(std::abs(slack(sigma_a_cone(m, Ca)) - (Ca - d.sigma_a_sq)) < tol);
    CHECK(std::abs(slack(sigma_b_cone(m, Cb)) - (d.sigma_b_sq - Cb)) < tol);
    CHECK(std::abs(slack(conformal_cone(m, CK)) - (CK * d.sigma_b_sq - d.sigma_a_sq) / (CK + 1)) <
          tol);
    CHECK(std::abs(slack(validity_cone(m)) - d.sigma_b_sq) < tol);
    CHECK((slack(conformal_cone(m, CK)) >= 0) == (d.K * d.K <= CK));
  }
}

TEST_CASE("metric.triangle.e_gld_quadratic") {
  std::mt19937 rng(21u);
  for (int trial = 0; trial < 300; ++trial) {
    const Tri2 p = testing::random_triangle(rng, 0.2);
    const Sq3 l0 = testing::squared_lengths(p);
    const Eigen::Matrix2d J = testing::random_map(rng, 5.0), J0 = testing::random_map(rng, 5.0);
    const Sq3 l1 = testing::squared_lengths(testing::apply(J, p));
    const Sq3 lr = testing::squared_lengths(testing::apply(J0, p));
    const LinearMetricMap m = linear_metric_map(l0);
    // Identity reference: ½‖JᵀJ − I‖²_F, zero at l0.
    const Quadratic3 gl = e_gld_quadratic(m, MetricCoords{1.0, 0.0, 0.0});
    const double ref = 0.5 * (J.transpose() * J - Eigen::Matrix2d::Identity()).squaredNorm();
    CHECK(std::abs(gl(l1) - ref) < 1e-11 * (1.0 + ref));
    CHECK(std::abs(gl(l0)) < 1e-12);
    CHECK(std::abs(gl(l1) - 0.5 * distortion(m, l1).e_gl) < 1e-11 * (1.0 + ref));
    // Reference map J0: (A−A0)² + 4|η−η0|² = ½‖JᵀJ − J0ᵀJ0‖²_F (same chart).
    const Quadratic3 gld = e_gld_quadratic(m, metric_coords(m, lr));
    const double ref2 = 0.5 * (J.transpose() * J - J0.transpose() * J0).squaredNorm();
    CHECK(std::abs(gld(l1) - ref2) < 1e-10 * (1.0 + ref2));
    CHECK(std::abs(gld(lr)) < 1e-10);
    // P is PSD (rank <= 3): xᵀPx >= 0 on random directions.
    for (int k = 0; k < 5; ++k) {
      const Sq3 x{std::normal_distribution<double>()(rng), std::normal_distribution<double>()(rng),
                  std::normal_distribution<double>()(rng)};
      double xpx = 0;
      for (int r = 0; r < 3; ++r) xpx += x[r] * dot3(gld.P[r], x);
      CHECK(xpx >= -1e-12);
    }
  }
}

TEST_CASE("metric.triangle.validity") {
  CHECK(is_valid_triangle({1, 1, 1}));
  CHECK_FALSE(is_valid_triangle({1, 1, 4}));  // lengths 1, 1, 2: flat
  CHECK_FALSE(is_valid_triangle({1, 1, 9}));
  CHECK_FALSE(is_valid_triangle({0, 1, 1}));
  CHECK_FALSE(is_valid_triangle({NAN, 1, 1}));
  const Distortion d = distortion(Sq3{1, 1, 1}, Sq3{1, 1, 9});
  CHECK_FALSE(d.valid);
  CHECK(d.sigma_b_sq <= 0);
  CHECK(std::isinf(d.tau));
  // A > 2|η| ⇔ strict triangle inequality, on random (l0, l1) triples.
  std::mt19937 rng(9u);
  std::uniform_real_distribution<double> u(0.01, 2.0);
  int valid = 0, invalid = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Sq3 l0 = testing::squared_lengths(testing::random_triangle(rng, 0.1));
    const Sq3 l1{u(rng), u(rng), u(rng)};
    const MetricCoords c = metric_coords(l0, l1);
    const bool pd = c.A > 2 * c.eta_abs();
    CHECK(pd == is_valid_triangle(l1));
    (pd ? valid : invalid)++;
  }
  CHECK(valid > 100);
  CHECK(invalid > 100);
}

TEST_CASE("metric.triangle.gradients_fd") {
  std::mt19937 rng(13u);
  for (int trial = 0; trial < 300; ++trial) {
    const Tri2 p = testing::random_triangle(rng, 0.2);
    const Sq3 l0 = testing::squared_lengths(p);
    const Sq3 l1 = testing::squared_lengths(testing::apply(testing::random_map(rng, 5.0), p));
    const LinearMetricMap m = linear_metric_map(l0);
    const Distortion d0 = distortion(m, l1);
    if (d0.eta_abs < 1e-3 || std::abs(d0.sigma_a_sq - 1 / d0.sigma_b_sq) < 1e-3) continue;
    struct F {
      double (*value)(const Distortion&);
      Vec3d (*grad)(const LinearMetricMap&, const Sq3&);
    };
    const F fs[] = {
        {[](const Distortion& d) { return d.eta_abs; }, eta_abs_gradient},
        {[](const Distortion& d) { return d.sigma_a_sq; }, sigma_a_sq_gradient},
        {[](const Distortion& d) { return d.sigma_b_sq; }, sigma_b_sq_gradient},
        {[](const Distortion& d) { return d.tau; }, tau_gradient},
        {[](const Distortion& d) { return d.beta; }, beta_gradient},
        {[](const Distortion& d) { return d.e_gl; }, e_gl_gradient},
    };
    for (const F& f : fs) {
      const Vec3d g = f.grad(m, l1);
      for (int j = 0; j < 3; ++j) {
        const double h = 1e-6 * l1[j];
        Sq3 lp = l1, lm = l1;
        lp[j] += h;
        lm[j] -= h;
        const double fd = (f.value(distortion(m, lp)) - f.value(distortion(m, lm))) / (2 * h);
        const double gscale = std::abs(g[0]) + std::abs(g[1]) + std::abs(g[2]);
        CHECK(std::abs(fd - g[j]) < 1e-6 * gscale);
      }
    }
  }
}

}  // namespace
}  // namespace bdflat::metric
