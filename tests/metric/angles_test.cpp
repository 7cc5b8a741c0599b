// Tests for metric/angles.h: angles against long-double references on well-shaped
// triangles and known angles of constructed slivers, derivatives against central finite
// differences, and the triangle-inequality classification.
#include "metric/angles.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "metric/metric_test_support.h"

namespace bdflat::metric {
namespace {

using testing::P2;
using testing::Tri2;

TEST_CASE("metric.angles.well_shaped_vs_long_double") {
  const unsigned seed = 99u;
  CAPTURE(seed);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 2000; ++trial) {
    const Tri2 p = testing::random_triangle(rng, 0.1);
    const Sq3 l = testing::squared_lengths(p);
    const std::array<double, 3> a = corner_angles(l);
    for (int k = 0; k < 3; ++k) {
      const long double li = l[(k + 1) % 3], lj = l[(k + 2) % 3], lk = l[k];
      const long double ref = std::acos((li + lj - lk) / (2.0L * std::sqrt(li * lj)));
      CHECK(std::abs(a[k] - static_cast<double>(ref)) < 1e-13 * static_cast<double>(ref));
    }
    CHECK(std::abs(a[0] + a[1] + a[2] - std::numbers::pi) < 1e-14);
    // cotangents
    const std::array<double, 3> c = corner_cotangents(l);
    for (int k = 0; k < 3; ++k) CHECK(c[k] == doctest::Approx(1.0 / std::tan(a[k])).epsilon(1e-12));
  }
}

TEST_CASE("metric.angles.slivers_known_angles") {
  for (double deg : {10.0, 1.0, 1e-2, 1e-3, 1e-4, 1e-5}) {
    CAPTURE(deg);
    const double theta = deg * std::numbers::pi / 180.0;
    // Isosceles needle, apex angle θ at corner 0: l0 = 4 sin²(θ/2), legs 1.
    const double s = 2.0 * std::sin(0.5 * theta);
    const std::array<double, 3> a = corner_angles({s * s, 1.0, 1.0});
    CHECK(std::abs(a[0] - theta) < 1e-14 * theta);
    CHECK(std::abs(a[1] - 0.5 * (std::numbers::pi - theta)) < 1e-14);
    // The naive law of cosines loses this angle entirely for small θ:
    // acos(1 − s²/2) has absolute error ~ sqrt(ε).
    const std::array<double, 3> b = corner_angles({1.0, 1.0, s * s});
    CHECK(std::abs(b[2] - theta) < 1e-14 * theta);
  }
  // Caps with exact dyadic squared lengths: (0,0), (1,0), (1/2, 2^-e); the base angles are
  // θ = atan(2^(1-e)), the apex π − 2θ.
  for (int e = 4; e <= 24; e += 4) {
    CAPTURE(e);
    const double y = std::ldexp(1.0, -e);
    const Tri2 p{P2(0.5, y), P2(0.0, 0.0), P2(1.0, 0.0)};
    const std::array<double, 3> a = corner_angles(testing::squared_lengths(p));
    const long double th = std::atan(2.0L * static_cast<long double>(y));
    CHECK(std::abs(a[1] - static_cast<double>(th)) < 1e-14 * static_cast<double>(th));
    CHECK(std::abs(a[2] - static_cast<double>(th)) < 1e-14 * static_cast<double>(th));
    CHECK(std::abs(a[0] - static_cast<double>(std::numbers::pi_v<long double> - 2 * th)) < 1e-14);
  }
}

TEST_CASE("metric.angles.gradients_fd_and_identities") {
  std::mt19937 rng(17u);
  for (int trial = 0; trial < 500; ++trial) {
    const Sq3 l = testing::squared_lengths(testing::random_triangle(rng, 0.1));
    const auto d = angle_gradients(l);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * l[j];
      Sq3 lp = l, lm = l;
      lp[j] += h;
      lm[j] -= h;
      const auto ap = corner_angles(lp), am = corner_angles(lm);
      for (int k = 0; k < 3; ++k) {
        const double fd = (ap[k] - am[k]) / (2 * h);
        CHECK(std::abs(fd - d[k][j]) < 1e-7 * (std::abs(d[k][j]) + 1.0 / l[j]));
      }
      // Σ_k α_k = π ⇒ column sums vanish.
      CHECK(std::abs(d[0][j] + d[1][j] + d[2][j]) < 1e-12 / l[j]);
    }
    // The one-pass kernel gives the same values.
    const AngleData ad = angle_data(l);
    const auto ang = corner_angles(l);
    const auto cot = corner_cotangents(l);
    for (int k = 0; k < 3; ++k) {
      CHECK(ad.angle[k] == ang[k]);
      CHECK(ad.cot[k] == cot[k]);
      for (int j = 0; j < 3; ++j) CHECK(ad.d_angle[k][j] == d[k][j]);
    }
    // Scale invariance: D·l = 0.
    for (int k = 0; k < 3; ++k) {
      CHECK(std::abs(d[k][0] * l[0] + d[k][1] * l[1] + d[k][2] * l[2]) < 1e-12);
    }
  }
}

TEST_CASE("metric.angles.triangle_check") {
  CHECK(check_triangle({1, 1, 1}) == TriangleCheck::kValid);
  CHECK(check_triangle({1, 1, 4}) == TriangleCheck::kDegenerate);
  CHECK(check_triangle({1, 1, 4.000001}) == TriangleCheck::kViolated);
  CHECK(check_triangle({1, 1, 3.999999}) == TriangleCheck::kValid);
  CHECK(check_triangle({1, 0, 1}) == TriangleCheck::kNonPositiveLength);
  CHECK(check_triangle({1, -1, 1}) == TriangleCheck::kNonPositiveLength);
  CHECK(check_triangle({1, NAN, 1}) == TriangleCheck::kNonFinite);
  CHECK(check_triangle({1, INFINITY, 1}) == TriangleCheck::kNonFinite);
  CHECK(std::string(to_string(TriangleCheck::kViolated)) == "triangle inequality violated");
  CHECK(triangle_area({1, 1, 1}) == doctest::Approx(std::sqrt(3.0) / 4).epsilon(1e-15));
  // Degenerate limit: angles 0, 0, π.
  const std::array<double, 3> a = corner_angles({1, 1, 4});
  CHECK(a[2] == doctest::Approx(std::numbers::pi));
  CHECK(a[0] == 0.0);
}

}  // namespace
}  // namespace bdflat::metric
