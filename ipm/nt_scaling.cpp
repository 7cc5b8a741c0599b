// Nesterov-Todd scaling in closed form [Vandenberghe 2010, CVXOPT notes §4.3]; see cones.h.
// lambda per SOC uses the cancellation-free form
//   lambda = sqrt(|s|_J |z|_J) (gamma, ((gamma + zb0) sb1 + (gamma + sb0) zb1) / (sb0 + zb0 + 2
//   gamma)).
#include <cmath>
#include <vector>

#include "ipm/cones.h"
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

void apply_w2_power(const NtScaling& W,
                    const ConeSet& K,
                    const Eigen::VectorXd& v,
                    Eigen::VectorXd& out,
                    bool inverse) {
  out.resize(K.rows());
  const double* w = W.w.data();
  if (inverse) {
    for (int32_t i = 0; i < K.nonneg(); ++i) out[i] = v[i] / (w[i] * w[i]);
  } else {
    for (int32_t i = 0; i < K.nonneg(); ++i) out[i] = w[i] * w[i] * v[i];
  }
  const double sign = inverse ? -1.0 : 1.0;
  kernels::parallel_for(K.num_soc(), [&](int64_t k) {
    const int32_t o = K.soc_offset(static_cast<int32_t>(k)), n = K.soc_dim(static_cast<int32_t>(k));
    const double eta = W.eta[static_cast<size_t>(k)];
    const double scale = inverse ? 1.0 / (eta * eta) : eta * eta;
    if (n == 3) {
      soc_w2<3>(w + o, scale, sign, v.data() + o, out.data() + o, 3);
    } else {
      soc_w2<0>(w + o, scale, sign, v.data() + o, out.data() + o, n);
    }
  });
}

}  // namespace

void NtScaling::apply_w2(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  apply_w2_power(*this, K, v, out, false);
}

void NtScaling::apply_winv2(const ConeSet& K,
                            const Eigen::VectorXd& v,
                            Eigen::VectorXd& out) const {
  apply_w2_power(*this, K, v, out, true);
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
