// Per-triangle metric math [CLW16 §3.2, §4.2, §4.3, App. A]; see triangle_metric.h for
// the chart convention. Accuracy: A, η, det M are evaluated from error-free numerators
// (detail::dot2), so that they are accurate for slivers whose squared lengths are exact;
// in general the result is backward stable in (l0, l1).
#include "metric/triangle_metric.h"

#include <algorithm>
#include <limits>

#include "metric/eft.h"

namespace bdflat::metric {

using detail::DD;

double t_squared(const Sq3& l) {
  // 16 Area² = 4 l_i l_j − (l_i + l_j − l_k)², k = index of the largest entry (so the
  // result is symmetric under permutations). s = l_i + l_j − l_k is kept as a
  // double-double and the difference of the two products is formed error-free.
  int k = 0;
  if (l[1] > l[k]) k = 1;
  if (l[2] > l[k]) k = 2;
  const double li = l[(k + 1) % 3];
  const double lj = l[(k + 2) % 3];
  const DD t = detail::two_sum(li, lj);
  const DD u = detail::two_sum(t.hi, -l[k]);
  const double s_hi = u.hi;
  const double s_lo = u.lo + t.lo;
  const DD p = detail::two_prod(li, lj);
  const DD q = detail::two_prod(s_hi, s_hi);
  const DD r = detail::two_sum(4.0 * p.hi, -q.hi);
  return r.hi + (r.lo + 4.0 * p.lo - q.lo - 2.0 * s_hi * s_lo - s_lo * s_lo);
}

bool is_valid_triangle(const Sq3& l) {
  for (double x : l) {
    if (!std::isfinite(x) || !(x > 0.0)) return false;
  }
  return t_squared(l) > 0.0;
}

LinearMetricMap linear_metric_map(const Sq3& l0) {
  const double a0 = l0[0], b0 = l0[1], c0 = l0[2];
  LinearMetricMap m;
  m.t_sq = t_squared(l0);
  m.t = std::sqrt(m.t_sq);  // NaN if t_sq < 0, as documented
  m.a0 = a0;
  m.a_num = {detail::sum3(-a0, b0, c0), detail::sum3(a0, -b0, c0), detail::sum3(a0, b0, -c0)};
  m.im_num = {b0 - c0, -a0, a0};
  // [CLW16 §4.3]: A = Σ a_num_k l1_k / T².
  for (int k = 0; k < 3; ++k) m.A[k] = m.a_num[k] / m.t_sq;
  // [CLW16 App. A]: Re η = (a0b0 + a0c0 − (b0−c0)²)/(2a0T²) a1 + (−a0+b0−c0)/(2T²) b1
  //   + (−a0−b0+c0)/(2T²) c1, which is (a1/a0 − A)/2 because A + 2Re η = M11 = a1/a0.
  m.re = {0.5 * (1.0 / a0 - m.A[0]), -0.5 * m.A[1], -0.5 * m.A[2]};
  // [CLW16 App. A]: Im η = (b0−c0)/(2a0T) a1 − b1/(2T) + c1/(2T).
  const double s = 1.0 / (2.0 * a0 * m.t);
  for (int k = 0; k < 3; ++k) m.im[k] = m.im_num[k] * s;
  return m;
}

MetricCoords metric_coords(const LinearMetricMap& map, const Sq3& l1) {
  MetricCoords c;
  c.A = detail::dot2(map.a_num, l1) / map.t_sq;
  c.re = 0.5 * (l1[0] / map.a0 - c.A);
  c.im = detail::dot2(map.im_num, l1) / (2.0 * map.a0 * map.t);
  return c;
}

MetricCoords metric_coords(const Sq3& l0, const Sq3& l1) {
  return metric_coords(linear_metric_map(l0), l1);
}

double eta_abs_sq_symmetric(const Sq3& l0, const Sq3& l1) {
  const double a0 = l0[0], b0 = l0[1], c0 = l0[2];
  const double a1 = l1[0], b1 = l1[1], c1 = l1[2];
  const double t2 = t_squared(l0);
  // [CLW16 §4.3], the chart-free expression.
  const double num = b0 * c0 * a1 * a1 + a0 * c0 * b1 * b1 + a0 * b0 * c1 * c1 +
                     c0 * (-a0 - b0 + c0) * a1 * b1 + b0 * (-a0 + b0 - c0) * a1 * c1 +
                     a0 * (a0 - b0 - c0) * b1 * c1;
  return num / (t2 * t2);
}

Distortion distortion(const LinearMetricMap& map, const Sq3& l1) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const MetricCoords c = metric_coords(map, l1);
  Distortion d;
  d.A = c.A;
  d.re = c.re;
  d.im = c.im;
  d.eta_abs = c.eta_abs();
  d.sigma_a_sq = c.A + 2.0 * d.eta_abs;  // [Eq. 1]
  d.sigma_a = std::sqrt(d.sigma_a_sq);
  // det M = (det J)² = (Area1/Area0)² = T²(l1)/T²(l0); σb² = det M / σa² avoids the
  // cancellation of A − 2|η| [Eq. 2] when the image is nearly degenerate.
  d.det = t_squared(l1) / map.t_sq;
  d.e_gl = 2.0 * ((c.A - 1.0) * (c.A - 1.0) + 4.0 * d.eta_abs * d.eta_abs);
  d.valid = d.det > 0.0 && c.A > 0.0 && std::isfinite(d.det);
  if (!d.valid) {
    d.sigma_b_sq = std::min(0.0, c.A - 2.0 * d.eta_abs);
    d.sigma_b = 0.0;
    d.K = kInf;
    d.k = 1.0;
    d.tau = kInf;
    d.beta = kInf;
    return d;
  }
  d.sigma_b_sq = d.det / d.sigma_a_sq;
  d.sigma_b = std::sqrt(d.sigma_b_sq);
  d.K = d.sigma_a / d.sigma_b;  // [Eq. 3]
  // k = (σa − σb)/(σa + σb) = (σa² − σb²)/(σa + σb)² = 4|η|/(σa + σb)² [§3.1].
  d.k = 4.0 * d.eta_abs / ((d.sigma_a + d.sigma_b) * (d.sigma_a + d.sigma_b));
  d.tau = std::max(d.sigma_a_sq, 1.0 / d.sigma_b_sq);
  d.beta = d.sigma_a_sq + 1.0 / d.sigma_b_sq;
  return d;
}

Distortion distortion(const Sq3& l0, const Sq3& l1) {
  return distortion(linear_metric_map(l0), l1);
}

namespace {
ConeRows cone(const Vec3d& row0, double h0, const LinearMetricMap& map) {
  ConeRows c;
  c.G[0] = row0;
  for (int j = 0; j < 3; ++j) {
    c.G[1][j] = -2.0 * map.re[j];
    c.G[2][j] = -2.0 * map.im[j];
  }
  c.h = {h0, 0.0, 0.0};
  return c;
}
Vec3d scaled(const Vec3d& v, double s) { return {s * v[0], s * v[1], s * v[2]}; }
}  // namespace

ConeRows sigma_a_cone(const LinearMetricMap& map, double Ca) { return cone(map.A, Ca, map); }

ConeRows sigma_b_cone(const LinearMetricMap& map, double Cb) {
  return cone(scaled(map.A, -1.0), -Cb, map);
}

ConeRows conformal_cone(const LinearMetricMap& map, double CK) {
  // [CLW16 §4.2]: K² < CK ⇔ A > 2|η| (CK+1)/(CK−1) ⇔ A (CK−1)/(CK+1) >= 2|η|.
  return cone(scaled(map.A, -(CK - 1.0) / (CK + 1.0)), 0.0, map);
}

ConeRows validity_cone(const LinearMetricMap& map) { return cone(scaled(map.A, -1.0), 0.0, map); }

Quadratic3 e_gld_quadratic(const LinearMetricMap& map, const MetricCoords& ref) {
  Quadratic3 f;
  for (int r = 0; r < 3; ++r) {
    for (int j = 0; j < 3; ++j) {
      f.P[r][j] =
          2.0 * (map.A[r] * map.A[j] + 4.0 * (map.re[r] * map.re[j] + map.im[r] * map.im[j]));
    }
    f.q[r] = -2.0 * (ref.A * map.A[r] + 4.0 * (ref.re * map.re[r] + ref.im * map.im[r]));
  }
  f.c = ref.A * ref.A + 4.0 * (ref.re * ref.re + ref.im * ref.im);
  return f;
}

Vec3d eta_abs_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const MetricCoords c = metric_coords(map, l1);
  const double r = c.eta_abs();
  if (!(r > 0.0)) return {0.0, 0.0, 0.0};
  Vec3d g;
  for (int j = 0; j < 3; ++j) g[j] = (c.re * map.re[j] + c.im * map.im[j]) / r;
  return g;
}

Vec3d sigma_a_sq_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const Vec3d ge = eta_abs_gradient(map, l1);
  return {map.A[0] + 2.0 * ge[0], map.A[1] + 2.0 * ge[1], map.A[2] + 2.0 * ge[2]};
}

Vec3d sigma_b_sq_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const Vec3d ge = eta_abs_gradient(map, l1);
  return {map.A[0] - 2.0 * ge[0], map.A[1] - 2.0 * ge[1], map.A[2] - 2.0 * ge[2]};
}

Vec3d beta_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const Distortion d = distortion(map, l1);
  const Vec3d ga = sigma_a_sq_gradient(map, l1);
  const Vec3d gb = sigma_b_sq_gradient(map, l1);
  const double w = 1.0 / (d.sigma_b_sq * d.sigma_b_sq);
  return {ga[0] - w * gb[0], ga[1] - w * gb[1], ga[2] - w * gb[2]};
}

Vec3d tau_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const Distortion d = distortion(map, l1);
  if (d.sigma_a_sq >= 1.0 / d.sigma_b_sq) return sigma_a_sq_gradient(map, l1);
  return scaled(sigma_b_sq_gradient(map, l1), -1.0 / (d.sigma_b_sq * d.sigma_b_sq));
}

Vec3d e_gl_gradient(const LinearMetricMap& map, const Sq3& l1) {
  const MetricCoords c = metric_coords(map, l1);
  Vec3d g;
  for (int j = 0; j < 3; ++j) {
    g[j] = 4.0 * (c.A - 1.0) * map.A[j] + 16.0 * (c.re * map.re[j] + c.im * map.im[j]);
  }
  return g;
}

}  // namespace bdflat::metric
