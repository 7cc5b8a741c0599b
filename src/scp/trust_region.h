// Trust region on the SCP step, in log scale per edge: e_l·exp(−δ) ≤ e ≤ e_l·exp(δ), with
// the ratio test of actual vs predicted (linear-model) decrease of ‖K − K0‖∞ [NW06 §4.1,
// Alg. 4.1], added to [CLW16 §7.2] for models whose linearization is far off over the full
// step (measured on helmet / femur, see scp::Settings::trust_region).
// Invariant: the returned radius lies in [rule.min_radius, rule.max_radius].
#pragma once

#include <Eigen/Core>

namespace bdflat::scp {

struct TrustRule {
  double min_radius = 1e-3;    // δ floor (log scale: e may change by a factor exp(±δ))
  double max_radius = 7.0;     // δ cap (exp(7) ~ 1100: the box is then inactive in practice)
  double shrink_ratio = 0.25;  // ρ below this (or a cut step s < 1): δ ← shrink_factor·δ
  double grow_ratio = 0.75;    // ρ above this, full step (s = 1) on the box: δ ← 2δ
  double shrink_factor = 0.5;  // see shrink_ratio
};

// One accepted SCP step, as the radius rule sees it.
struct TrustStep {
  double actual_decrease = 0;  // ‖r_l‖∞ − ‖K(e_{l+1}) − K0‖∞ (> 0 for an accepted step)
  double predicted_decrease = 0;  // ‖r_l‖∞ − ‖r_l − J_l(e_{l+1} − e_l)‖∞ (linear model)
  double step = 1;                // accepted line-search step s
  double log_ratio = 0;           // d = max_e |log(e_{l+1}/e_l)| of the accepted step
};

// ρ = actual / predicted (1 when the model predicted no decrease but the error fell).
[[nodiscard]] double trust_ratio(const TrustStep& t);
// The radius after step t taken with radius delta:
//   ρ < shrink_ratio or s < 1: shrink_factor·δ;  ρ > grow_ratio, s = 1 and d ≥ δ/2: 2δ;
//   else δ.
[[nodiscard]] double next_trust_radius(double delta, const TrustStep& t, const TrustRule& rule);
// max_e |log(a_e / b_e)| (a, b > 0, same size).
[[nodiscard]] double max_log_ratio(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace bdflat::scp
