// Cone operations and closed-form NT scaling; formulas in cones.h.
#include "ipm/cones.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ipm/jordan.h"
#include "kernels/parallel_for.h"

namespace bdflat::ipm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double tail_norm(const double* u, int32_t n) {
  double acc = 0.0;
  for (int32_t i = 1; i < n; ++i) acc += u[i] * u[i];
  return std::sqrt(acc);
}

// J-norm squared u0^2 - ||u1||^2 computed as (u0 - |u1|)(u0 + |u1|).
double jdot_self(const double* u, int32_t n) {
  const double t = tail_norm(u, n);
  return (u[0] - t) * (u[0] + t);
}

// Largest alpha >= 0 with u + alpha d in Q^n, u in int Q^n: the smallest positive root of
// f(a) = (u0 + a d0)^2 - ||u1 + a d1||^2 = A a^2 + 2 B a + C (C > 0), inf if none.
double soc_step(const double* u, const double* d, int32_t n) {
  double dd = 0.0, ud = 0.0;
  for (int32_t i = 1; i < n; ++i) {
    dd += d[i] * d[i];
    ud += u[i] * d[i];
  }
  const double a = d[0] * d[0] - dd;
  const double b = u[0] * d[0] - ud;
  const double c = std::max(jdot_self(u, n), 0.0);
  if (c == 0.0) return 0.0;
  const double disc = b * b - a * c;
  if (a < 0.0) {  // one positive root
    const double sq = std::sqrt(std::max(disc, 0.0));
    return b >= 0.0 ? (b + sq) / (-a) : c / (-b + sq);
  }
  if (b >= 0.0 || disc < 0.0) return kInf;
  return c / (-b + std::sqrt(disc));
}

}  // namespace

ConeSet::ConeSet(const ConeDims& dims) : l_(dims.nonneg), m_(dims.total_rows()) {
  int32_t o = l_;
  for (int32_t d : dims.soc) {
    off_.push_back(o);
    dim_.push_back(d);
    o += d;
  }
}

double ConeSet::min_margin(const Eigen::VectorXd& u) const {
  double m = kInf;
  for (int32_t i = 0; i < l_; ++i) m = std::min(m, u[i]);
  const double soc_min = -kernels::parallel_max(num_soc(), -kInf, [&](int64_t k) {
    const double* p = u.data() + off_[static_cast<size_t>(k)];
    return -(p[0] - tail_norm(p, dim_[static_cast<size_t>(k)]));
  });
  return std::min(m, soc_min);
}

double ConeSet::max_step(const Eigen::VectorXd& u,
                         const Eigen::VectorXd& du,
                         double alpha_max) const {
  double a = alpha_max;
  for (int32_t i = 0; i < l_; ++i) {
    if (du[i] < 0.0) a = std::min(a, -u[i] / du[i]);
  }
  const double soc = -kernels::parallel_max(num_soc(), -kInf, [&](int64_t k) {
    const auto o = off_[static_cast<size_t>(k)];
    return -soc_step(u.data() + o, du.data() + o, dim_[static_cast<size_t>(k)]);
  });
  return std::max(0.0, std::min(a, soc));
}

void ConeSet::add_identity(Eigen::VectorXd& u, double t) const {
  for (int32_t i = 0; i < l_; ++i) u[i] += t;
  for (int32_t o : off_) u[o] += t;
}

void ConeSet::product(const Eigen::VectorXd& u,
                      const Eigen::VectorXd& v,
                      Eigen::VectorXd& w) const {
  w.resize(m_);
  for (int32_t i = 0; i < l_; ++i) w[i] = u[i] * v[i];
  kernels::parallel_for(num_soc(), [&](int64_t k) {
    const int32_t o = off_[static_cast<size_t>(k)], n = dim_[static_cast<size_t>(k)];
    soc_jordan_product(u.data() + o, v.data() + o, w.data() + o, n);
  });
}

void ConeSet::spectral_correction(const Eigen::VectorXd& v,
                                  double lo,
                                  double hi,
                                  Eigen::VectorXd& d) const {
  d.resize(m_);
  auto move = [lo, hi](double l) { return spectral_move(l, lo, hi); };
  for (int32_t i = 0; i < l_; ++i) d[i] = move(v[i]);
  kernels::parallel_for(num_soc(), [&](int64_t k) {
    const int32_t o = off_[static_cast<size_t>(k)], n = dim_[static_cast<size_t>(k)];
    const double* a = v.data() + o;
    const double t = tail_norm(a, n);
    const double d1 = move(a[0] + t), d2 = move(a[0] - t);
    d[o] = 0.5 * (d1 + d2);
    // ||v1|| = 0: both eigenvalues equal, d1 = d2 and the tail is zero for any direction.
    const double f = t > 0.0 ? 0.5 * (d1 - d2) / t : 0.0;
    for (int32_t i = 1; i < n; ++i) d[o + i] = f * a[i];
  });
}

// u o w = v: w0 = (u0 v0 - u1'v1)/(u0^2 - |u1|^2), w1 = (v1 - w0 u1)/u0.
void ConeSet::inverse_product(const Eigen::VectorXd& u,
                              const Eigen::VectorXd& v,
                              Eigen::VectorXd& w) const {
  w.resize(m_);
  for (int32_t i = 0; i < l_; ++i) w[i] = v[i] / u[i];
  kernels::parallel_for(num_soc(), [&](int64_t k) {
    const int32_t o = off_[static_cast<size_t>(k)], n = dim_[static_cast<size_t>(k)];
    const double *a = u.data() + o, *b = v.data() + o;
    double dot = 0.0;
    for (int32_t i = 1; i < n; ++i) dot += a[i] * b[i];
    const double w0 = (a[0] * b[0] - dot) / jdot_self(a, n);
    for (int32_t i = 1; i < n; ++i) w[o + i] = (b[i] - w0 * a[i]) / a[0];
    w[o] = w0;
  });
}

}  // namespace bdflat::ipm
