// Automatic cone placement: the greedy rule on the conformal scale factor [BCGB08 §4; the
// cone placement of Boundary First Flattening, SC17 §5.3]. Solve the Poisson equation
// L u = K_hat − K0 for the log scale factor of the conformal metric with the current cones
// (scale_factor_solver.h; cones and free boundary vertices are Dirichlet u = 0, so their
// curvature is free), put the next cone at the eligible vertex of largest |u|, repeat until
//   max u − min u <= 2 log(cone_sigma)   (per component)
// and every cone angle lies in [kMinConeAngle, kMaxConeAngle], or max_cones are placed.
// A cone's angle is the one the conformal solution induces: K_hat_c = K0_c + (L u)_c, so
// Gauss-Bonnet holds by construction (Σ L u = 0); the final angles are corrected so it holds
// to rounding and, with a quantum Q, rounded to multiples of Q keeping it exact.
// Why this criterion: e^{u} is the scale of the conformal map, and the V1 energy of a
// conformal map whose scale spans [e^{min u}, e^{max u}] is at best e^{(max u − min u)/2}
// (global scale balanced), so cone_sigma is the max √τ a conformal map with these cones
// reaches to first order; SCP starts from it and only lowers max √τ [CLW16 §8.1].
// Eligible: interior, referenced, not free, not a given cone, not next to any cone (the
// last rule is dropped when nothing else is left and the cones are not valid yet).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::cone_placement {

using mesh::Index;

// Placement keeps a cone only if its angle lies in this range (radians): a cone of angle
// near 0 collapses its neighbourhood, above 4π the layout winds more than twice.
inline constexpr double kMinConeAngle = 0.25 * 3.14159265358979323846;
inline constexpr double kMaxConeAngle = 4 * 3.14159265358979323846;

struct Settings {
  double cone_sigma = 2.0;  // target: e^{(max u − min u)/2} <= cone_sigma (> 1)
  int32_t max_cones = 64;   // cap on the number of cones placed (given cones not counted)
  double quantum = 0;       // 0: exact angles; Q > 0: angles multiples of Q (2π/Q integer)

  [[nodiscard]] Status validate() const;
};

enum class StopReason {
  kTargetReached,  // scale-factor range within 2 log(cone_sigma), angles valid
  kMaxCones,       // max_cones placed (the range may still exceed the target)
  kNoCandidates,   // no eligible vertex left
};
const char* to_string(StopReason r) noexcept;

struct Cone {
  Index vertex = mesh::kInvalid;
  double angle = 0;  // final target angle sum (radians)
};

struct HistoryEntry {
  int32_t num_cones = 0;   // placed so far
  double log_range = 0;    // max over components of max u − min u
  double worst_angle = 0;  // the placed cone angle farthest outside the valid range (or 2π)
};

struct Result {
  std::vector<double> theta_hat;  // given targets plus the placed cones (NaN = free)
  std::vector<Cone> cones;        // placed cones, in placement order (rounded-away ones dropped)
  StopReason stop = StopReason::kTargetReached;
  std::string message;                // why placement stopped, with the numbers
  double target_log_range = 0;        // 2 log(cone_sigma)
  double log_range = 0;               // u range of the greedy's last solve
  double final_log_range = 0;         // u range re-solved with the final (rounded) angles
  double gauss_bonnet_residual = 0;   // max |Σ K_hat − 2πχ| over fully prescribed components
  std::vector<HistoryEntry> history;  // one entry per solve of the greedy
  int32_t num_clamped = 0;  // placed cones whose induced angle was outside the valid range
                            // at the stop (max_cones / no candidates): clamped, the excess
                            // spread over the other cones (cone_angles.h)
  int32_t num_factorizations = 0;
  double seconds = 0;
};

// e0: squared edge lengths (a valid metric); given_theta: per vertex the given target angle
// sum or NaN (free); interior vertices at 2π are flat. Given cones need not satisfy
// Gauss-Bonnet (placed cones absorb the rest). Errors: sizes, invalid settings, a component
// whose cones cannot get valid angles even after clamping (e.g. a sphere needs 3), numerics.
[[nodiscard]] Expected<Result> place_cones(const mesh::Topology& topo,
                                           const Eigen::VectorXd& e0,
                                           const std::vector<double>& given_theta,
                                           const Settings& settings = {});

}  // namespace bdflat::cone_placement
