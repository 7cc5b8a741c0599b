// The SSP08 energy of CETM [SSP08 §2, Eq. 8-9; CLW16 §8.2] and Milnor's Lobachevsky
// function. Per triangle f(λ) = ½ Σ α_k λ_k + Σ Л(α_k) with λ_k = log l_k satisfies
// ∂f/∂λ_k = α_k/2 (law of sines: the Л' = −log(2 sin α) terms cancel ½ Σ λ_k dα_k up to
// log R Σ dα_k = 0), so with λ_m = λ0_m + u_a + u_b over the endpoints of edge m,
// ∂(2f)/∂u_c = Σ_{m≠c} α_m = π − α_c and F below has ∇F = Θ − Σα.
#include <array>
#include <cmath>
#include <numbers>

#include "cetm/cetm.h"
#include "curvature/curvature.h"
#include "metric/angles.h"

namespace bdflat::cetm {
namespace {

constexpr int kClausenTerms = 40;

// c_k = ζ(2k) / (k (2k+1) (2π)^{2k}), k = 1..kClausenTerms, for the series
// Cl₂(θ) = θ − θ log|θ| + Σ_k c_k θ^{2k+1}, |θ| < 2π (Abramowitz–Stegun 27.8.2 form).
std::array<double, kClausenTerms + 1> clausen_coefficients() {
  std::array<double, kClausenTerms + 1> c{};
  const double two_pi = 2.0 * std::numbers::pi;
  for (int k = 1; k <= kClausenTerms; ++k) {
    double zeta = 0.0;
    const double pi2 = std::numbers::pi * std::numbers::pi;
    if (k == 1) {
      zeta = pi2 / 6.0;
    } else if (k == 2) {
      zeta = pi2 * pi2 / 90.0;
    } else {
      // Direct sum to M plus the Euler–Maclaurin tail Σ_{m>M} m^{-s} ≈
      // M^{1-s}/(s−1) − ½ M^{-s} + s M^{-s-1}/12, s = 2k >= 6 (remainder < M^{-s-3}).
      const int M = 200;
      const double s = 2.0 * k, Md = M;
      for (int m = M; m >= 1; --m) zeta += std::pow(static_cast<double>(m), -s);
      zeta += std::pow(Md, 1.0 - s) / (s - 1.0) - 0.5 * std::pow(Md, -s) +
              s * std::pow(Md, -s - 1.0) / 12.0;
    }
    c[k] = zeta / (k * (2.0 * k + 1.0) * std::pow(two_pi, 2.0 * k));
  }
  return c;
}

// Clausen function Cl₂(θ) = −∫_0^θ log|2 sin(t/2)| dt for θ ∈ [0, π].
double clausen_0_pi(double theta) {
  static const std::array<double, kClausenTerms + 1> kCoefficients = clausen_coefficients();
  if (theta == 0.0) return 0.0;
  const double t2 = theta * theta;
  double sum = 0.0, p = theta * t2;  // θ^{2k+1}
  for (int k = 1; k <= kClausenTerms; ++k) {
    const double term = kCoefficients[k] * p;
    sum += term;
    if (std::abs(term) < 1e-18 * std::abs(sum)) break;
    p *= t2;
  }
  return theta - theta * std::log(theta) + sum;
}

}  // namespace

double lobachevsky(double x) {
  // Л(x) = ½ Cl₂(2x); Cl₂ is odd and 2π-periodic.
  const double two_pi = 2.0 * std::numbers::pi;
  double theta = std::fmod(2.0 * x, two_pi);
  if (theta < 0) theta += two_pi;
  if (theta > std::numbers::pi) return -0.5 * clausen_0_pi(two_pi - theta);
  return 0.5 * clausen_0_pi(theta);
}

Eigen::VectorXd scaled_metric(const mesh::Topology& topo,
                              const Eigen::VectorXd& e0,
                              const Eigen::VectorXd& u) {
  Eigen::VectorXd e(topo.num_edges);
  for (mesh::Index i = 0; i < topo.num_edges; ++i) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    e[i] = std::exp(u[ev[0]] + u[ev[1]]) * e0[i];
  }
  return e;
}

double energy(const mesh::Topology& topo,
              const Eigen::VectorXd& e0,
              const Eigen::VectorXd& u,
              const Eigen::VectorXd& target_angle_sums) {
  const Eigen::VectorXd e = scaled_metric(topo, e0, u);
  double F = 0.0;
  std::vector<int> faces_at(static_cast<size_t>(topo.num_vertices), 0);
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const metric::Sq3 l = curvature::face_squared_lengths(topo, e, f);
    const std::array<double, 3> a = metric::corner_angles(l);
    double ft = 0.0;
    for (int k = 0; k < 3; ++k) ft += 0.5 * a[k] * std::log(l[k]) + lobachevsky(a[k]);
    F += 2.0 * ft;
    for (mesh::Index v : topo.faces[static_cast<size_t>(f)]) ++faces_at[static_cast<size_t>(v)];
  }
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const double theta = std::isnan(target_angle_sums[v]) ? 0.0 : target_angle_sums[v];
    F -= (faces_at[static_cast<size_t>(v)] * std::numbers::pi - theta) * u[v];
  }
  return F;
}

}  // namespace bdflat::cetm
