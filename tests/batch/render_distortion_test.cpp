// Per-face singular values of the 3D -> UV map against known affine maps: J = R(phi)
// diag(s1, s2) R(psi) applied to triangles in randomly rotated planes, flips, scaling.
#include "render_distortion.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "render_colormap.h"
#include "render_histogram.h"

namespace bdflat::cli {
namespace {

using Mat2 = std::array<double, 4>;  // row-major [[a, b], [c, d]]

Mat2 rotation(double t) { return {std::cos(t), -std::sin(t), std::sin(t), std::cos(t)}; }
Mat2 mul(const Mat2& x, const Mat2& y) {
  return {x[0] * y[0] + x[1] * y[2], x[0] * y[1] + x[1] * y[3], x[2] * y[0] + x[3] * y[2],
          x[2] * y[1] + x[3] * y[3]};
}

// A 3D orthonormal frame (e1, e2) of a random plane.
std::pair<mesh::Vec3, mesh::Vec3> random_plane(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  mesh::Vec3 a{n(rng), n(rng), n(rng)}, b{n(rng), n(rng), n(rng)};
  auto norm = [](mesh::Vec3& v) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& x : v) x /= l;
  };
  norm(a);
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  for (size_t i = 0; i < 3; ++i) b[i] -= d * a[i];
  norm(b);
  return {a, b};
}

TEST_CASE("render.distortion.known_affine_maps") {
  const unsigned seed = 20261218;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), s(0.2, 3.0), ang(0, 6.283185307179586);
  for (int trial = 0; trial < 200; ++trial) {
    CAPTURE(seed);
    CAPTURE(trial);
    double s1 = s(rng), s2 = s(rng);
    if (s1 < s2) std::swap(s1, s2);
    const Mat2 J = mul(mul(rotation(ang(rng)), Mat2{s1, 0, 0, s2}), rotation(ang(rng)));
    const auto [e1, e2] = random_plane(rng);
    const mesh::Vec3 origin{u(rng), u(rng), u(rng)};
    std::array<std::array<double, 2>, 3> local{};
    for (auto& l : local) l = {u(rng), u(rng)};
    // Counter-clockwise in the local frame, so the map keeps its orientation.
    const double area = (local[1][0] - local[0][0]) * (local[2][1] - local[0][1]) -
                        (local[2][0] - local[0][0]) * (local[1][1] - local[0][1]);
    if (std::abs(area) < 0.05) continue;
    if (area < 0) std::swap(local[1], local[2]);
    std::array<mesh::Vec3, 3> p{};
    std::array<mesh::Vec2, 3> q{};
    for (size_t k = 0; k < 3; ++k) {
      for (size_t i = 0; i < 3; ++i)
        p[k][i] = origin[i] + local[k][0] * e1[i] + local[k][1] * e2[i];
      q[k] = {J[0] * local[k][0] + J[1] * local[k][1] + 0.3,
              J[2] * local[k][0] + J[3] * local[k][1] - 1.7};
    }
    const FaceDistortion d = face_distortion(p[0], p[1], p[2], q[0], q[1], q[2]);
    CHECK(d.sigma_a == doctest::Approx(s1).epsilon(1e-10));
    CHECK(d.sigma_b == doctest::Approx(s2).epsilon(1e-10));
    CHECK(d.valid());
    CHECK(d.sqrt_tau() == doctest::Approx(std::max(s1, 1 / s2)).epsilon(1e-10));
    CHECK(d.k() == doctest::Approx((s1 - s2) / (s1 + s2)).epsilon(1e-10));
    // The same triangle with its corners rotated.
    const FaceDistortion r = face_distortion(p[1], p[2], p[0], q[1], q[2], q[0]);
    CHECK(r.sigma_a == doctest::Approx(s1).epsilon(1e-10));
    CHECK(r.sigma_b == doctest::Approx(s2).epsilon(1e-10));
    // Mirrored UVs: a flip, sigma_b < 0, sqrt(tau) infinite.
    const FaceDistortion f = face_distortion(p[0], p[1], p[2], {-q[0][0], q[0][1]},
                                             {-q[1][0], q[1][1]}, {-q[2][0], q[2][1]});
    CHECK(f.sigma_b == doctest::Approx(-s2).epsilon(1e-10));
    CHECK_FALSE(f.valid());
    CHECK(std::isinf(f.sqrt_tau()));
    CHECK(f.k() == 1.0);
  }
}

TEST_CASE("render.distortion.closed_form_cases") {
  // Uniform scaling by 2: sigma = 2, sqrt(tau) = 2, k = 0.
  const FaceDistortion sc = singular_values_2x2(2, 0, 0, 2);
  CHECK(sc.sigma_a == doctest::Approx(2));
  CHECK(sc.sigma_b == doctest::Approx(2));
  CHECK(sc.k() == doctest::Approx(0));
  // Shear [[1, t], [0, 1]]: sigma = sqrt(1 + t^2/4) +- t/2.
  const double t = 1.5;
  const FaceDistortion sh = singular_values_2x2(1, t, 0, 1);
  CHECK(sh.sigma_a == doctest::Approx(std::sqrt(1 + t * t / 4) + t / 2));
  CHECK(sh.sigma_b == doctest::Approx(std::sqrt(1 + t * t / 4) - t / 2));
  CHECK(sh.sigma_a * sh.sigma_b == doctest::Approx(1));  // det = 1
  // Isometry of a 3D right triangle into the plane; zero-area 3D triangle is invalid.
  const FaceDistortion iso =
      face_distortion({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0}, {1, 0}, {0, 1});
  CHECK(iso.sigma_a == doctest::Approx(1));
  CHECK(iso.sigma_b == doctest::Approx(1));
  CHECK(iso.area_3d == doctest::Approx(0.5));
  const FaceDistortion deg =
      face_distortion({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0}, {1, 0}, {0, 1});
  CHECK_FALSE(deg.valid());
}

TEST_CASE("render.colormap.paper_scale") {
  // Dark blue at no distortion, red from sqrt(tau) = 4 / k = 0.4 on [CLW16 §9.1].
  const Rgb none{0.0, 0.0, 0.5}, red{1.0, 0.0, 0.0};
  CHECK(measure_color(1.0, Measure::kSqrtTau) == none);
  CHECK(measure_color(0.0, Measure::kK) == none);
  CHECK(measure_color(4.0, Measure::kSqrtTau) == red);
  CHECK(measure_color(7.0, Measure::kSqrtTau) == red);
  CHECK(measure_color(0.4, Measure::kK) == red);
  CHECK(measure_color(INFINITY, Measure::kSqrtTau) == red);
  // In between: more red, less blue as the distortion grows.
  const Rgb a = measure_color(2.0, Measure::kSqrtTau), b = measure_color(3.5, Measure::kSqrtTau);
  CHECK(a[0] < b[0]);
  CHECK(a[2] > b[2]);
  CHECK(parse_measure("k") == Measure::kK);
  CHECK(parse_measure("sqrt_tau") == Measure::kSqrtTau);
  CHECK_FALSE(parse_measure("tau2").has_value());
}

TEST_CASE("render.histogram.area_weighted") {
  // Values 1.05 (area 1), 2.5 (area 2), 9 and +inf (area 1 each) over [1, 5] in 4 bins.
  const Histogram h = area_histogram({1.05, 2.5, 9.0, INFINITY, 0.5}, {1, 2, 1, 1, 0}, 1, 5, 4);
  REQUIRE(h.fraction.size() == 4);
  CHECK(h.fraction[0] == doctest::Approx(0.2));
  CHECK(h.fraction[1] == doctest::Approx(0.4));
  CHECK(h.fraction[2] == doctest::Approx(0.0));
  CHECK(h.fraction[3] == doctest::Approx(0.4));  // 9 and inf land in the last bin
  CHECK(h.above == doctest::Approx(0.4));
  const MeasureSummary s = summarize_measure({1.0, 3.0}, {3, 1});
  CHECK(s.max == 3.0);
  CHECK(s.mean == doctest::Approx(1.5));
}

}  // namespace
}  // namespace bdflat::cli
