// Sequential convex programming for bounded-distortion cone metrics [CLW16 §7, §8.2]:
// linearize K at e_l, solve the SOCP of variants::ProblemBuilder, backtrack by halving the
// step from e_l toward the SOCP solution e* until ‖K(e) − K0‖∞ decreases, repeat until flat;
// once the error is below 1° hand over to the CETM Newton finisher [SSP08]. Subproblems are
// solved inexactly while the error is large (Settings::subproblem_tol_*).
// Invariant: every accepted SCP iterate lies in the bounded set (it is a convex combination
// of e_l and e*, both in the convex set [§7.2]; an inexact e* slightly outside is first
// pulled in toward c·e0, and every trial is re-checked); a CETM result that leaves it is
// rejected.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cetm/cetm.h"
#include "ipm/settings.h"
#include "ipm/status.h"
#include "kernels/expected.h"
#include "variants/problem_builder.h"

namespace bdflat::scp {

enum class Status {
  kFlat,     // ‖K − K0‖∞ ≤ flat_tol_abs
  kNotFlat,  // stopped early (max iterations, time limit, no progress); e is the last iterate
  kError,    // a subproblem could not be solved at all (see message); e is the last iterate
};
const char* to_string(Status s) noexcept;  // "flat", "not_flat", "error"

enum class StopReason {
  kFlat,           // the curvature error reached flat_tol_abs
  kMaxIterations,  // max_iterations SCP iterations
  kTimeLimit,      // time_limit_s
  kNoProgress,     // max_halvings halvings did not lower the curvature error
  kSolverFailure,  // the IPM returned no usable point (infeasible / numerical error)
};
const char* to_string(StopReason r) noexcept;

struct Settings {
  int32_t max_iterations = 500;                                   // SCP iterations cap [§7.2]
  double time_limit_s = std::numeric_limits<double>::infinity();  // wall clock cap (s)
  double flat_tol_abs = 1e-10;  // flat when ‖K(e) − K0‖∞ ≤ this (radians)
  int32_t max_halvings = 30;    // backtracking halvings of s in e_l + s(e* − e_l)
  bool use_cetm = true;         // CETM finisher once the error < cetm_threshold [§8.2]
  double cetm_threshold = 0.017453292519943295;  // 1° in radians [§8.2]
  double cetm_threshold_rel = 0.05;   // and only once the error < this × the error at e0: on
                                      // fine meshes the per-vertex error of e0 is often < 1°
                                      // already, and CETM alone would skip the optimization
  int32_t cetm_min_iterations = 1;    // SCP iterations before CETM may run (same reason)
  double cetm_retry_factor = 0.1;     // after a failed CETM, retry once the error < factor × then
  double cetm_stall_step = 1.0 / 16;  // also try CETM below cetm_threshold once an accepted SCP
                                      // step is <= this (SCP stalls: bff-input/maze starts at
                                      // 6e-6 rad and SCP crawls at 3.8e-6 with λ ~ 3e7)
  double bound_tol_rel = 1e-6;  // relative bound slack accepted for a trial point / CETM result
  // Inexact subproblems: SCP step l solves its SOCP only to the gap/feasibility tolerance
  //   tol_l = clamp(subproblem_tol_factor · ‖K(e_l) − K0‖∞, ipm.tol_gap_rel, subproblem_tol_max),
  // rounded up to a power of ten (ipm::Solver::set_stopping_rules: one analysis per run). The
  // line search only needs a descent direction; the tolerance tightens as the error falls.
  // Defaults measured on 6 models (see tools/run_dataset.sh notes): -27% IPM iterations at
  // equal max √τ; 1e-3 / 1e-3 saves 68% but costs up to 1.4% in max √τ.
  double subproblem_tol_max = 1e-4;     // loosest IPM tolerance (1e-8 = exact solves)
  double subproblem_tol_factor = 1e-4;  // tol_l per radian of curvature error
  int32_t subproblem_max_iter = 0;      // IPM iteration cap per SCP step (0: ipm.max_iter)
  bool record_iterates = false;         // keep every accepted iterate in Summary::iterates (tests)
  std::string dump_cbf_prefix;        // if set: subproblem l is written to <prefix><l>.cbf (replay)
  variants::BuilderSettings builder;  // variant, soft/hard curvature, λ rule
  ipm::Settings ipm;                  // interior-point solver settings for every subproblem
  cetm::Settings cetm;                // finisher settings

  [[nodiscard]] bdflat::Status validate() const;
};

struct IterationRecord {
  int32_t iteration = 0;        // 1-based SCP iteration (CETM records carry the next number)
  bool cetm = false;            // true for the CETM finisher step
  double curvature_error = 0;   // ‖K − K0‖∞ after the step (radians)
  double energy = 0;            // E(e) of the variant after the step
  double lambda = 0;            // λ_l of the subproblem (0 for CETM)
  double step = 0;              // accepted step s (1, 1/2, ...; 0 if rejected)
  int32_t halvings = 0;         // backtracking halvings
  int32_t ipm_iterations = 0;   // IPM iterations (CETM: Newton iterations)
  double ipm_tol = 0;           // gap/feasibility tolerance of the subproblem (0 for CETM)
  double pulled_to_bounds = 0;  // e* was outside the bounds: 1 − θ of the pull toward c·e0
  std::string ipm_status;       // ipm::to_string(status) or cetm::to_string(status)
  double seconds = 0;           // wall time of this iteration
};

struct Summary {
  Status status = Status::kError;
  StopReason reason = StopReason::kSolverFailure;
  std::string message;                   // the stopping rule with its numbers
  std::vector<IterationRecord> history;  // one record per SCP iteration / CETM attempt
  int32_t iterations = 0;                // SCP iterations taken
  double initial_curvature_error = 0;    // at e0
  double final_curvature_error = 0;      // at e
  double initial_energy = 0;             // E(e0)
  double final_energy = 0;               // E(e)
  bool cetm_accepted = false;            // the final metric came from CETM
  int32_t cetm_attempts = 0;
  double seconds = 0;                     // total wall time
  double ipm_seconds = 0;                 // time inside ipm::Solver::solve
  double cetm_seconds = 0;                // time inside cetm::solve
  int32_t ipm_analyses = 0;               // symbolic analyses (1: one solver per run)
  int32_t ipm_iterations = 0;             // IPM iterations over all SCP steps
  Eigen::VectorXd e;                      // final squared lengths (original units)
  std::vector<Eigen::VectorXd> iterates;  // e_0, e_1, ... if Settings::record_iterates
};

using ProgressCallback = std::function<void(const IterationRecord&)>;

// ‖K(e) − K0‖∞ over the constrained vertices (0 if none). e must be a valid metric.
[[nodiscard]] double curvature_error(const mesh::Topology& topo,
                                     const Eigen::VectorXd& e,
                                     const Eigen::VectorXd& target_curvature,
                                     const std::vector<uint8_t>& constrained);

// Runs SCP from input.e0. Errors (Expected) only for invalid settings / input (builder
// validation) or a failed solver setup; outcomes are in Summary::status.
[[nodiscard]] Expected<Summary> minimize(variants::BuilderInput input,
                                         const Settings& settings,
                                         const ProgressCallback& progress = {});

}  // namespace bdflat::scp
