// Final cone angles: Gauss-Bonnet made exact and optional quantization [CLW16 Eq. 4].
// Per component with every vertex prescribed, Σ_v K_hat(v) = 2πχ must hold (K_hat =
// 2π − θ interior, π − θ boundary); the placed cones carry the correction. With a quantum
// Q (2π/Q an integer), every placed angle becomes a multiple of Q in [Q, 4π]: round to the
// nearest, then move the |m| cones closest to the other rounding by ±Q until the sum is
// right again (largest remainder), so Gauss-Bonnet stays exact. A component with a free
// boundary vertex has no Gauss-Bonnet constraint: its cones are only clamped and rounded.
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::cone_placement {

inline constexpr double kTwoPi = 2 * std::numbers::pi;

struct AngleBounds {
  double min = 0;  // radians
  double max = 0;
};

// theta: per-vertex targets (NaN = free), modified in place at the vertices `placed`.
// First every placed angle is clamped into `bounds`; on a closed component what the clamp
// changed goes to the other placed cones in proportion to their room to the bound (angle
// sum kept); *num_clamped counts the clamped cones. Then quantum = 0: each component's
// residual spread evenly over its placed cones; Q > 0: rounding as above.
// Errors (kInvalidCones): cones that cannot all fit into `bounds`, a component whose given
// angles leave a residual that is not a multiple of Q, or whose cones cannot absorb the
// correction within [Q, 4π].
[[nodiscard]] Status finalize_cone_angles(const mesh::Topology& topo,
                                          const std::vector<mesh::Index>& placed,
                                          double quantum,
                                          AngleBounds bounds,
                                          std::vector<double>* theta,
                                          int32_t* num_clamped);

// Rounds x to the nearest multiple of q in [q, floor(4π/q) q].
[[nodiscard]] double round_angle(double x, double q);

}  // namespace bdflat::cone_placement
