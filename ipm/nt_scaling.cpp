// Nesterov-Todd scaling in closed form [Vandenberghe 2010, CVXOPT notes §4.3]; see cones.h.
// lambda per SOC uses the cancellation-free form
//   lambda = sqrt(|s|_J |z|_J) (gamma, ((gamma + zb0) sb1 + (gamma + sb0) zb1) / (sb0 + zb0 + 2
//   gamma)).
#include <cmath>
#include <vector>

#include "ipm/cones.h"
#include "ipm/jordan.h"
#include "kernels/parallel_for.h"

namespace bdflat::ipm {
namespace {

double jnorm(const double* u, int32_t n) {
  double t = 0.0;
  for (int32_t i = 1; i < n; ++i) t += u[i] * u[i];
  t = std::sqrt(t);
  const double v = (u[0] - t) * (u[0] + t);
  return v > 0.0 && u[0] > 0.0 ? std::sqrt(v) : 0.0;
}

// W = eta [[a, q'], [q, I + q q'/(1 + a)]] with wb = (a, q), a^2 - |q|^2 = 1 (a Lorentz boost).
inline void soc_w(const double* wb, double eta, const double* v, double* out, int32_t n) {
  double qv = 0.0;
  for (int32_t i = 1; i < n; ++i) qv += wb[i] * v[i];
  const double c = v[0] + qv / (1.0 + wb[0]);
  out[0] = eta * (wb[0] * v[0] + qv);
  for (int32_t i = 1; i < n; ++i) out[i] = eta * (v[i] + c * wb[i]);
}

// W^{-1} = (1/eta) [[a, -q'], [-q, I + q q'/(1 + a)]].
inline void soc_winv(const double* wb, double eta, const double* v, double* out, int32_t n) {
  double qv = 0.0;
  for (int32_t i = 1; i < n; ++i) qv += wb[i] * v[i];
  const double c = -v[0] + qv / (1.0 + wb[0]);
  const double ie = 1.0 / eta;
  out[0] = ie * (wb[0] * v[0] - qv);
  for (int32_t i = 1; i < n; ++i) out[i] = ie * (v[i] + c * wb[i]);
}

}  // namespace

bool NtScaling::compute(const ConeSet& K, const Eigen::VectorXd& s, const Eigen::VectorXd& z) {
  const int32_t m = K.rows();
  lambda.resize(m);
  w.resize(m);
  eta.resize(static_cast<size_t>(K.num_soc()));
  bool good = true;
  for (int32_t i = 0; i < K.nonneg(); ++i) {
    if (!(s[i] > 0.0 && z[i] > 0.0)) good = false;
    w[i] = std::sqrt(s[i] / z[i]);
    lambda[i] = std::sqrt(s[i] * z[i]);
  }
  std::vector<char> bad(static_cast<size_t>(K.num_soc()), 0);
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    const double *sp = s.data() + o, *zp = z.data() + o;
    const double sn = jnorm(sp, n), zn = jnorm(zp, n);
    if (!(sn > 0.0 && zn > 0.0)) {
      bad[static_cast<size_t>(k)] = 1;
      return;
    }
    double dot = 0.0;
    for (int32_t i = 0; i < n; ++i) dot += sp[i] * zp[i];
    const double gamma = std::sqrt(0.5 * (1.0 + dot / (sn * zn)));
    const double sb0 = sp[0] / sn, zb0 = zp[0] / zn;
    double* wb = w.data() + o;
    double* lam = lambda.data() + o;
    wb[0] = (sb0 + zb0) / (2.0 * gamma);
    const double c = 1.0 / (sb0 + zb0 + 2.0 * gamma), r = std::sqrt(sn * zn);
    for (int32_t i = 1; i < n; ++i) {
      const double sbi = sp[i] / sn, zbi = zp[i] / zn;
      wb[i] = (sbi - zbi) / (2.0 * gamma);
      lam[i] = r * c * ((gamma + zb0) * sbi + (gamma + sb0) * zbi);
    }
    lam[0] = r * gamma;
    eta[static_cast<size_t>(k)] = std::sqrt(sn / zn);
  });
  for (char b : bad) good = good && b == 0;
  return good;
}

void NtScaling::apply_w(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  out.resize(K.rows());
  for (int32_t i = 0; i < K.nonneg(); ++i) out[i] = w[i] * v[i];
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    if (n == 3) {  // fast path: the constant dimension lets the compiler unroll
      soc_w(w.data() + o, eta[static_cast<size_t>(k)], v.data() + o, out.data() + o, 3);
    } else {
      soc_w(w.data() + o, eta[static_cast<size_t>(k)], v.data() + o, out.data() + o, n);
    }
  });
}

void NtScaling::apply_winv(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  out.resize(K.rows());
  for (int32_t i = 0; i < K.nonneg(); ++i) out[i] = v[i] / w[i];
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    if (n == 3) {
      soc_winv(w.data() + o, eta[static_cast<size_t>(k)], v.data() + o, out.data() + o, 3);
    } else {
      soc_winv(w.data() + o, eta[static_cast<size_t>(k)], v.data() + o, out.data() + o, n);
    }
  });
}

void NtScaling::apply_ds(const ConeSet& K,
                         const Eigen::VectorXd& v,
                         const Eigen::VectorXd& t,
                         Eigen::VectorXd& out) const {
  out.resize(K.rows());
  for (int32_t i = 0; i < K.nonneg(); ++i) out[i] = -(w[i] * (w[i] * v[i] + t[i]));
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    const double e = eta[static_cast<size_t>(k)];
    double* ok = out.data() + o;
    auto one = [&](double* u, int32_t nn) {  // u = W v + t, out = -W u
      soc_w(w.data() + o, e, v.data() + o, u, nn);
      for (int32_t i = 0; i < nn; ++i) u[i] += t[o + i];
      soc_w(w.data() + o, e, u, ok, nn);
      for (int32_t i = 0; i < nn; ++i) ok[i] = -ok[i];
    };
    if (n == 3) {
      double u[3];
      one(u, 3);
    } else {
      thread_local std::vector<double> u;
      u.resize(static_cast<size_t>(n));
      one(u.data(), n);
    }
  });
}

void NtScaling::scaled_product(const ConeSet& K,
                               bool with_lambda,
                               double a,
                               const Eigen::VectorXd& ds,
                               const Eigen::VectorXd& dz,
                               Eigen::VectorXd& out) const {
  out.resize(K.rows());
  for (int32_t i = 0; i < K.nonneg(); ++i) {
    double u = ds[i] / w[i], v = w[i] * dz[i];
    if (with_lambda) u = lambda[i] + a * u, v = lambda[i] + a * v;
    out[i] = u * v;
  }
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    const double e = eta[static_cast<size_t>(k)];
    auto one = [&](double* u, double* v, int32_t nn) {
      soc_winv(w.data() + o, e, ds.data() + o, u, nn);
      soc_w(w.data() + o, e, dz.data() + o, v, nn);
      if (with_lambda) {
        for (int32_t i = 0; i < nn; ++i) u[i] = lambda[o + i] + a * u[i];
        for (int32_t i = 0; i < nn; ++i) v[i] = lambda[o + i] + a * v[i];
      }
      soc_jordan_product(u, v, out.data() + o, nn);
    };
    if (n == 3) {
      double u[3], v[3];
      one(u, v, 3);
    } else {
      thread_local std::vector<double> u, v;
      u.resize(static_cast<size_t>(n));
      v.resize(static_cast<size_t>(n));
      one(u.data(), v.data(), n);
    }
  });
}

namespace {

// W^2 = eta^2 (2 wb wb' - J) and W^{-2} = eta^{-2} (2 Jwb (Jwb)' - J) with J = diag(1, -I)
// [Vandenberghe 2010, §4.3]: one pass over v without the W v intermediate (sign = -1: W^{-2}).
template <int32_t N>
inline void soc_w2(
    const double* wb, double scale, double sign, const double* v, double* out, int32_t n) {
  if constexpr (N > 0) n = N;
  double wv = wb[0] * v[0];
  for (int32_t i = 1; i < n; ++i) wv += sign * wb[i] * v[i];
  const double c = 2.0 * wv;
  out[0] = scale * (c * wb[0] - v[0]);
  for (int32_t i = 1; i < n; ++i) out[i] = scale * (c * sign * wb[i] + v[i]);
}

// (add - less)[i] with null operands 0.
inline double shift(const W2Operands& a, int32_t i) {
  const double p = a.add != nullptr ? a.add[i] : 0.0;
  return a.less != nullptr ? p - a.less[i] : p;
}

// One cone's rows [o, o+n) of out = W^{+-2} (v - sub) + (add - less); null operands are 0.
// The operands are read once and out written once (the solves' dz and residual passes).
template <int32_t N>
inline void soc_w2_fused(const double* wb,
                         double scale,
                         double sign,
                         const W2Operands& a,
                         int32_t o,
                         int32_t n,
                         double* tmp) {
  if constexpr (N > 0) n = N;
  const double* v = a.v + o;
  if (a.sub != nullptr) {
    for (int32_t i = 0; i < n; ++i) tmp[i] = v[i] - a.sub[o + i];
    v = tmp;
  }
  double* out = a.out + o;
  soc_w2<N>(wb, scale, sign, v, out, n);
  if (a.add != nullptr || a.less != nullptr) {
    for (int32_t i = 0; i < n; ++i) out[i] = shift(a, o + i) + out[i];
  }
}

void apply_w2_power(const NtScaling& W, const ConeSet& K, const W2Operands& a, bool inverse) {
  const double* w = W.w.data();
  for (int32_t i = 0; i < K.nonneg(); ++i) {
    const double v = a.sub != nullptr ? a.v[i] - a.sub[i] : a.v[i];
    const double o = inverse ? v / (w[i] * w[i]) : w[i] * w[i] * v;
    a.out[i] = a.add != nullptr || a.less != nullptr ? shift(a, i) + o : o;
  }
  const double sign = inverse ? -1.0 : 1.0;
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    const double eta = W.eta[static_cast<size_t>(k)];
    const double scale = inverse ? 1.0 / (eta * eta) : eta * eta;
    if (n == 3) {
      double tmp[3];
      soc_w2_fused<3>(w + o, scale, sign, a, o, 3, tmp);
    } else {
      thread_local std::vector<double> tmp;
      tmp.resize(static_cast<size_t>(n));
      soc_w2_fused<0>(w + o, scale, sign, a, o, n, tmp.data());
    }
  });
}

}  // namespace

void NtScaling::apply_w2(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  out.resize(K.rows());
  apply_w2_power(*this, K, W2Operands{v.data(), nullptr, nullptr, nullptr, out.data()}, false);
}

void NtScaling::apply_winv2(const ConeSet& K,
                            const Eigen::VectorXd& v,
                            Eigen::VectorXd& out) const {
  out.resize(K.rows());
  apply_w2_power(*this, K, W2Operands{v.data(), nullptr, nullptr, nullptr, out.data()}, true);
}

void NtScaling::apply_w2(const ConeSet& K, const W2Operands& a) const {
  apply_w2_power(*this, K, a, false);
}

void NtScaling::apply_winv2(const ConeSet& K, const W2Operands& a) const {
  apply_w2_power(*this, K, a, true);
}

void NtScaling::soc_winv_block(const ConeSet& K, int32_t k, double* X, int32_t cols) const {
  const int32_t o = K.soc_offset(k), n = K.soc_dim(k);
  double tmp[64];
  std::vector<double> big;
  double* t = tmp;
  if (n > 64) {
    big.resize(static_cast<size_t>(n));
    t = big.data();
  }
  for (int32_t c = 0; c < cols; ++c) {
    double* col = X + static_cast<size_t>(c) * static_cast<size_t>(n);
    if (n == 3) {
      soc_winv(w.data() + o, eta[static_cast<size_t>(k)], col, t, 3);
      col[0] = t[0], col[1] = t[1], col[2] = t[2];
    } else {
      soc_winv(w.data() + o, eta[static_cast<size_t>(k)], col, t, n);
      for (int32_t i = 0; i < n; ++i) col[i] = t[i];
    }
  }
}

}  // namespace bdflat::ipm
