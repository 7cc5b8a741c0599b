// Local damping of the SCP step (ours, not [CLW16]; used by detail::Loop, loop.cpp). The
// linearized curvature of [CLW16 §7.1, App. C] fails first at a few vertices: on
// penner-closed-myles/femur the subproblem's point e* meets the linear model (model error ~0)
// while |K_v(e*) − K0_v| is 10–50× the current error at 20–60 of its 4376 vertices, so the
// halving line search of [§7.2] shortens the whole step (1/8–1/32 for 40 of its 58 iterations).
// Instead the proximal term's weight (variants::BuilderSettings::proximal_weight) grows on the
// edges of those vertices' faces, and the next subproblem moves them less while the rest of the
// mesh takes the longer step:
//   ν_v = |K_v(e*) − K0_v|, overshoot where ν_v > err_l = ‖K(e_l) − K0‖∞;
//   g_e = min(kGrowthCap, (ν_v / (½ err_l))²), the largest over the faces of e (kGrowthCap on
//         a face whose lengths at e* break the triangle inequality);
//   c_e ← min(kMaxScale, g_e·c_e) where g_e > 1, else max(1, kDecay·c_e).
// If more than kMaxOvershootFraction of the constrained vertices overshoot, the model is off
// everywhere, not locally (bff-input/cowhead: ~1000 of 14952), and no weight grows in that step.
// Invariant: every c_e is in [1, kMaxScale]. Internal: not installed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesh/mesh.h"

namespace bdflat::scp::detail {

// Measured on the shared models (bench/RESULTS.md, "Local damping"): growth per step at most 4,
// at most 100× the proximal weight, halved twice per step where the model holds.
inline constexpr double kGrowthCap = 4.0;
inline constexpr double kMaxScale = 100.0;
inline constexpr double kDecay = 0.25;
inline constexpr double kMaxOvershootFraction = 0.02;
// The damping starts once kShortStepsBeforeDamping accepted [CLW16] steps in a row were <=
// kShortStep (the crawl it is for); runs whose steps stay long are not changed by it.
inline constexpr double kShortStep = 0.125;
inline constexpr int32_t kShortStepsBeforeDamping = 2;

// g_e per edge (0 where nothing overshoots) for the subproblem's point e_star from an iterate
// with error err_l (> 0); all 0 past kMaxOvershootFraction.
[[nodiscard]] Eigen::VectorXd overshoot_growth(const mesh::Topology& topo,
                                               const Eigen::VectorXd& e_star,
                                               const Eigen::VectorXd& target_curvature,
                                               const std::vector<uint8_t>& constrained,
                                               double err_l);

// c ← the update above with growth g (same size; c is all 1 if it was empty).
void advance_damping(Eigen::VectorXd& c, const Eigen::VectorXd& g);

}  // namespace bdflat::scp::detail
