// Test helpers for metric/: planar triangles, affine maps, and the independent reference
// (explicit 2x2 Jacobian, its SVD and its metric tensor in the chart of triangle_metric.h).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>

#include "metric/triangle_metric.h"

namespace bdflat::metric::testing {

using P2 = Eigen::Vector2d;
using Tri2 = std::array<P2, 3>;

// Squared lengths of a planar triangle, l[k] = |p_{k+1} − p_{k+2}|² (edge opposite k).
inline Sq3 squared_lengths(const Tri2& p) {
  Sq3 l;
  for (int k = 0; k < 3; ++k) l[k] = (p[(k + 1) % 3] - p[(k + 2) % 3]).squaredNorm();
  return l;
}

inline double signed_area(const Tri2& p) {
  const P2 u = p[1] - p[0], v = p[2] - p[0];
  return 0.5 * (u.x() * v.y() - u.y() * v.x());
}

inline Tri2 apply(const Eigen::Matrix2d& J, const Tri2& p) {
  return {J * p[0], J * p[1], J * p[2]};
}

// Reference quantities of the linear map J (original triangle p, counter-clockwise).
struct Reference {
  double sigma_a, sigma_b, A, re, im;
};

inline Reference reference(const Eigen::Matrix2d& J, const Tri2& p) {
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
  Reference r;
  r.sigma_a = svd.singularValues()[0];
  r.sigma_b = svd.singularValues()[1];
  r.A = 0.5 * J.squaredNorm();
  // Chart of triangle_metric.h: corner 1 at the origin, corner 2 on the +x axis. A point
  // x of the plane has chart coordinates y = R (x − p1); the map in the chart is J Rᵀ and
  // its metric R JᵀJ Rᵀ.
  const P2 d = p[2] - p[1];
  const double c = d.x() / d.norm(), s = d.y() / d.norm();
  Eigen::Matrix2d R;
  R << c, s, -s, c;
  const Eigen::Matrix2d M = R * (J.transpose() * J) * R.transpose();
  r.re = 0.25 * (M(0, 0) - M(1, 1));
  r.im = 0.5 * M(0, 1);
  return r;
}

// A random counter-clockwise triangle with all angles >= min_angle (radians).
inline Tri2 random_triangle(std::mt19937& rng, double min_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    Tri2 p{P2(u(rng), u(rng)), P2(u(rng), u(rng)), P2(u(rng), u(rng))};
    if (signed_area(p) < 0) std::swap(p[1], p[2]);
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      const P2 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double ang = std::atan2(std::abs(e1.x() * e2.y() - e1.y() * e2.x()), e1.dot(e2));
      ok = ok && ang >= min_angle;
    }
    if (ok) return p;
  }
}

// A random orientation-preserving linear map with condition number <= max_cond.
inline Eigen::Matrix2d random_map(std::mt19937& rng, double max_cond) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (;;) {
    Eigen::Matrix2d J;
    J << u(rng), u(rng), u(rng), u(rng);
    if (J.determinant() <= 0) continue;
    Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
    if (svd.singularValues()[0] <= max_cond * svd.singularValues()[1]) return J;
  }
}

// A random map with entries in {−1.5, −1, ..., 1.5}: applied to dyadic coordinates with
// few significant bits, images and squared lengths are exact in double.
inline Eigen::Matrix2d random_dyadic_map(std::mt19937& rng, double max_cond) {
  std::uniform_int_distribution<int> u(-3, 3);
  for (;;) {
    Eigen::Matrix2d J;
    J << 0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng);
    if (J.determinant() <= 0) continue;
    Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
    if (svd.singularValues()[0] <= max_cond * svd.singularValues()[1]) return J;
  }
}

inline double rel_err(double x, double ref, double scale) {
  return std::abs(x - ref) / std::max(std::abs(scale), 1e-300);
}

}  // namespace bdflat::metric::testing
