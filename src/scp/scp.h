// Sequential convex programming for bounded-distortion cone metrics [CLW16 §7, §8.2]:
// linearize K at e_l, solve the SOCP of variants::ProblemBuilder (with a proximal term on the
// relative edge change by default, BuilderSettings::proximal_weight), backtrack by halving the
// step from e_l toward the SOCP solution e* until ‖K(e) − K0‖∞ decreases, repeat until flat;
// once the error is below 1° hand over to the CETM Newton finisher [SSP08]. Subproblems are
// solved inexactly while the error is large (Settings::subproblem_tol_*); a loose point that
// gives no descent is solved again exactly. Least-change flattening (flatten/) is tried
// before SCP steps near the end. (An opt-in trust region on e/e_l was deleted on 2026-12-24:
// with the proximal term it was worse on 7 of the 44 shipped models, bench/RESULTS.md.)
// Below 1° with CETM rejected, minimal-change endgame steps (endgame.cpp) with a stall rule;
// a flat CETM metric rejected only for its energy is the fallback of a run that ends not
// flat (Settings::cetm_fallback, cetm_fallback.cpp). The loop itself is detail::Loop (loop.h).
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
#include "flatten/least_change.h"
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
  kStalled,        // the endgame stall rule (Settings::endgame_stall_steps) with a CETM fallback
                   // at hand, or the [CLW16] steps after a stalled endgame stalled as well
  kStopped,        // Settings::should_stop returned true (a library caller's cancel)
};
const char* to_string(StopReason r) noexcept;

// Which step produced the returned metric (Summary::finisher).
enum class Finisher {
  kNone,          // not flat: the last SCP iterate (partial result)
  kStart,         // the start metric was flat already
  kScp,           // an SCP step of the [CLW16] subproblem
  kEndgame,       // a minimal-change (endgame) SCP step
  kCetm,          // an accepted CETM attempt [§8.2]
  kLeastChange,   // an accepted least-change flattening (flatten/least_change.h)
  kCetmFallback,  // a flat CETM or least-change metric rejected only by the energy gate,
                  // returned because the run ended not flat (Settings::cetm_fallback), or
                  // the conformal flat metric of e0 (Settings::flat_descent)
  kFlatDescent,   // that metric after descent steps along flat metrics (flat_descent.cpp)
};
const char* to_string(Finisher f) noexcept;  // "none", "start", "scp", "endgame", "cetm", ...

struct Settings {
  int32_t max_iterations = 500;                                   // SCP iterations cap [§7.2]
  double time_limit_s = std::numeric_limits<double>::infinity();  // wall clock cap (s)
  // Asked before each SCP iteration and its finishers, and once per IPM iteration (through
  // ipm::Settings::should_stop); true ends the run like the time limit, not flat with
  // the bounded metric reached (StopReason::kStopped). Empty: never.
  std::function<bool()> should_stop;
  double flat_tol_abs = 1e-10;  // flat when ‖K(e) − K0‖∞ ≤ this (radians)
  int32_t max_halvings = 30;    // backtracking halvings of s in e_l + s(e* − e_l)
  bool use_cetm = true;         // CETM finisher once the error < cetm_threshold [§8.2]
  double cetm_threshold = 0.017453292519943295;  // 1° in radians [§8.2]
  double cetm_threshold_rel = 0.05;   // and only once the error < this × the error at e0: on
                                      // fine meshes the per-vertex error of e0 is often < 1°
                                      // already, and CETM alone would skip the optimization.
                                      // From e0 this gate (if < 1) also keeps CETM out of
                                      // iteration 0; below it, an initial_metric goes to CETM
                                      // at once
  double cetm_retry_factor = 0.1;     // after a failed CETM, retry once the error < factor × then
  double cetm_stall_step = 1.0 / 16;  // also try CETM below cetm_threshold once an accepted SCP
                                      // step is <= this (SCP stalls: bff-input/maze starts at
                                      // 6e-6 rad and SCP crawls at 3.8e-6 with λ ~ 3e7)
  // A flat CETM metric is accepted only if its energy <= this × E(e_l). 4 until 2026-12-24
  // (on bff-input/cowhead CETM from 0.0096 rad gave max √τ 151: E 8.3 -> 2.3e4, the ∞-norm
  // gate lets ~1e4 vertices carry error); with the proximal term the accepted CETM steps of the
  // shipped set grew E by up to 2.6x (pegaso: max √τ 4.01 -> 6.43), and 1.05 sends those back
  // to SCP, which then ends lower (bench/RESULTS.md, "Proximal term").
  double cetm_max_energy_growth = 1.05;
  // Flat fallback: a flat CETM metric inside the bounds that fails only the energy gate above
  // is kept (the lowest-energy one if several); if the run then ends not flat (iteration or
  // time limit, stall, solver failure) it is returned instead, status flat, finisher
  // kCetmFallback. V4 on bff-input/cowhead: CETM gave a flat metric inside σb ≥ 1 with E 193
  // (13x E(e_l) = 14.87) and SCP + endgame then stalled at 1.9e-4 rad until the time limit.
  bool cetm_fallback = true;
  // Flat descent (flat_descent.cpp, ours): a run that ends not flat (iteration or time limit,
  // stall, no progress, solver failure; not a cancel) also tries CETM from e0 at its best
  // uniform scale, returns the lowest-energy flat metric at hand (that or the fallback) and
  // lowers its energy by descent steps along flat metrics (each an SCP subproblem at the flat
  // metric, restored to flat by least-change flattening, kept if E falls) until two steps
  // in a row gain < 0.1%, a step gains nothing, or max_iterations / time_limit_s (its steps
  // count as SCP iterations); a descent from the fallback that gains < 1% starts again from
  // the conformal start and the lower end is returned (flat_descent.cpp, kNoHeadway). Measured
  // (bench/RESULTS.md, "Flat descent", "Session 23"): bff-input/kitten (V1, no cones) ended on
  // a CETM fallback at max √τ 19.4 after 12 SCP iterations; now 23 descent steps from its
  // best-scaled CETM fallback (√τ 7.6) give 2.88. bff-input/punctured-torus: 2.276 -> 1.585.
  // Runs that end flat are unchanged.
  bool flat_descent = true;
  // Polish (ours): a run that ends flat also takes the flat-descent steps above from its flat
  // result (same rules and limits), so a finisher that stopped above the flat optimum is
  // lowered; its steps count as SCP iterations. Measured (bench/RESULTS.md, "Polish"), 41
  // flat shared models, V1: max √τ median −0.15%, up to −10.8% (cid moai), never higher, at a
  // median 1.73x the run time and 2 more iterations (26 on cowhead): off by default.
  bool polish = false;
  // Least-change flattening (flatten/least_change.h), ours: before an SCP step, once the
  // error is below cetm_threshold_rel × the initial one and the last SCP step lowered the
  // energy by less than 0.1% (Loop::energy_settled), and again only from a lower error than a
  // failed attempt's: Gauss–Newton with minimum-norm relative edge changes from e_l to a flat
  // metric, every trial inside the bounds; accepted if flat with energy <=
  // least_change_max_energy_growth × E(e_l) (no floor: V3–V5 energies are < 1), else kept as
  // the fallback (cetm_fallback) if flat, and the run goes on (CETM at its gates, SCP).
  // Measured (bench/RESULTS.md, "Least-change flattening"): a gate of 1.05 raised max √τ by
  // 1.5% on aircraft; tried before every step, V2 and V3 were accepted
  // while their energy was still falling (sculpt V2 +3.7%, V3 +26%, cube V1 +2% in max √τ).
  // An attempt costs 1-3 sparse Cholesky factorizations of J Jᵀ (|V|×|V|, one symbolic
  // analysis per run): 0.2 s at 43K faces (an SCP step there: ~3 s).
  bool use_least_change = true;
  double least_change_max_energy_growth = 1.01;
  flatten::Settings least_change;  // its tol_abs is replaced by flat_tol_abs
  double bound_tol_rel = 1e-6;     // relative bound slack accepted for a trial point / CETM result
  // Inexact subproblems: SCP step l solves its SOCP only to the gap/feasibility tolerance
  //   tol_l = clamp(subproblem_tol_factor · ‖K(e_l) − K0‖∞, ipm.tol_gap_rel, subproblem_tol_max),
  // rounded up to a power of ten (ipm::Solver::set_stopping_rules: one analysis per run). The
  // line search only needs a descent direction; the tolerance tightens as the error falls.
  // Defaults measured on 6 models (see tools/run_dataset.sh notes): -27% IPM iterations at
  // equal max √τ; 1e-3 / 1e-3 saves 68% but costs up to 1.4% in max √τ.
  double subproblem_tol_max = 1e-4;     // loosest IPM tolerance (1e-8 = exact solves)
  double subproblem_tol_factor = 1e-4;  // tol_l per radian of curvature error
  int32_t subproblem_max_iter = 0;      // IPM iteration cap per SCP step (0: ipm.max_iter)
  // Warm start of each SCP subproblem from the previous one's solution (same builder and
  // solver): ipm::Solver::set_warm_start with this weight; 0 = cold starts.
  double ipm_warm_start = 0.0;
  bool kkt_fallback = true;  // an unusable subproblem (IPM failure, not the time limit) is solved
                             // once more, exactly, by the other KKT path (normal equations <->
                             // quasidefinite; their failure modes differ: V4 on bff-input/face
                             // stopped on 'IPM max_iterations, gap 22.8' at SCP step 7)
  // Endgame (endgame.cpp): once ‖K − K0‖∞ < endgame_threshold and a CETM result was rejected
  // (it left the bounds or grew E; with CETM off: at once), the
  // subproblem becomes the minimal-change one (variants::BuilderSettings::min_change): the
  // smallest relative edge change meeting the linearized curvature inside the bounds, a
  // Newton-like step whose linearization error is O(‖r‖²). A failed endgame step (no usable
  // point or no descent) returns to the [CLW16] subproblem for the rest of the run. 0: off.
  double endgame_threshold = 0.017453292519943295;  // 1° in radians
  // Endgame stall rule: endgame_stall_steps consecutive accepted endgame steps that each lower
  // the error by less than endgame_stall_fraction of it stop the endgame. With a CETM fallback
  // the run ends at once (StopReason::kStalled, the fallback is returned); without one CETM is
  // tried once more from the stalled metric (it may give a fallback: then the same), else the
  // [CLW16] subproblem takes over, and if its steps stall by the same rule the run stops
  // (kStalled, not flat) instead of crawling to the time limit. Measured on V4 cowhead /
  // camelhead: endgame steps of 15-25 s lowered 1.87e-4 by 0.3% in 58 steps and 5.302e-4 by
  // < 1e-4 relative per step. 0 steps: off.
  int32_t endgame_stall_steps = 3;       // k consecutive slow steps (0: no stall rule)
  double endgame_stall_fraction = 0.01;  // a step is slow if err_new > (1 − this)·err_old
  // Warm start: SCP starts at this metric instead of e0 (empty: e0), e.g. the saved result
  // of an earlier run (bdflat param --initial-metric). e0 stays the reference of the
  // distortion, of the anchor c·e0 and of the CETM gate (cetm_threshold_rel). minimize()
  // rejects a start that is not a valid metric or lies outside the bounds (bound_tol_rel).
  Eigen::VectorXd initial_metric;
  bool record_iterates = false;  // keep every accepted iterate in Summary::iterates (tests)
  std::string dump_cbf_prefix;   // if set: subproblem l is written to <prefix><l>.cbf (replay)
  // Variant, soft/hard curvature, λ rule, the proximal term (3e-4 measured on the shipped
  // models, bench/RESULTS.md "Proximal term", against 0, the [CLW16] subproblem) and the
  // total-curvature rows (½, "Session 24"; V1 with free vertices only).
  variants::BuilderSettings builder{.proximal_weight = 3e-4, .total_curvature_factor = 0.5};
  ipm::Settings ipm;    // interior-point solver settings for every subproblem
  cetm::Settings cetm;  // finisher settings

  [[nodiscard]] bdflat::Status validate() const;
};

struct IterationRecord {
  int32_t iteration = 0;  // 1-based SCP iteration (CETM records carry the next number)
  // The step that made this record: kScp (a [CLW16] subproblem), kEndgame (a minimal-change
  // subproblem), kCetm (a CETM finisher attempt or the conformal start), kLeastChange,
  // kCetmFallback (the fallback returned at the end, Settings::cetm_fallback) or kFlatDescent
  // (a descent step along flat metrics after it, Settings::flat_descent).
  Finisher kind = Finisher::kScp;
  // A row of the V1 run without bounds that a run stopped by its bounds makes to name the
  // tightest bound that can be met (pipeline/tightest_bound.h), not of the run itself.
  bool tightest_bound_run = false;
  bool stalled = false;         // this step completed a stall (Settings::endgame_stall_steps)
  double curvature_error = 0;   // ‖K − K0‖∞ after the step (radians)
  double energy = 0;            // E(e) of the variant after the step
  double lambda = 0;            // λ_l of the subproblem (0 for CETM)
  double step = 0;              // accepted step s (1, 1/2, ...; 0 if rejected)
  int32_t halvings = 0;         // backtracking halvings
  int32_t ipm_iterations = 0;   // IPM iterations (CETM: Newton iterations)
  double ipm_tol = 0;           // gap/feasibility tolerance of the subproblem (0 for CETM)
  double pulled_to_bounds = 0;  // e* was outside the bounds: 1 − θ of the pull toward c·e0
  double model_error = 0;  // the linear model's ‖r_l − J_l(e* − e_l)‖∞ at the used e*
  ipm::Status ipm_status = ipm::Status::kSolved;            // the subproblem's (kScp, kEndgame)
  cetm::Status cetm_status = cetm::Status::kConverged;      // Newton's (kCetm)
  flatten::Status flatten_status = flatten::Status::kFlat;  // Gauss–Newton's (kLeastChange)
  std::string cetm_error;  // kCetm / kLeastChange: why the finisher could not run (empty: it
                           // ran, see cetm_status / flatten_status)
  // What else happened, in words for the log: "fallback KKT ldl", "energy grows 3.2x:
  // rejected, kept as fallback", "stalled: ...", the fallback's account (kCetmFallback).
  std::vector<std::string> notes;
  double seconds = 0;  // wall time of this iteration

  // A finisher's record (CETM, its fallback or least-change flattening), not an SCP step.
  [[nodiscard]] bool is_cetm() const {
    return kind == Finisher::kCetm || kind == Finisher::kCetmFallback ||
           kind == Finisher::kLeastChange;
  }
  // The status in words, as the log and the report's ipm_status show it: "solved (fallback KKT
  // ldl)", "max_iterations (energy grows 15.3x: rejected)", "error: ...", "cetm_fallback: ...".
  [[nodiscard]] std::string status_text() const;
};

// The fallbacks a run needed, counted over all its subproblems (the report's
// scp.solver_events). A run that needed none has zeros everywhere.
struct SolverEvents {
  int32_t factor_retries = 0;        // IPM refactorizations with a raised regularization shift
  int32_t best_iterate_returns = 0;  // IPM solves that returned their best, not last, iterate
  int32_t exact_resolves = 0;        // loose subproblems solved again at full accuracy
  int32_t kkt_path_switches = 0;     // subproblems solved again on the other KKT path
  int32_t unusable_subproblems = 0;  // SCP iterations whose subproblem gave no usable point
};

struct Summary {
  Status status = Status::kError;
  StopReason reason = StopReason::kSolverFailure;
  std::string message;                   // the stopping rule with its numbers
  std::vector<IterationRecord> history;  // one record per SCP iteration / CETM attempt
  int32_t iterations = 0;                // SCP iterations taken
  double initial_curvature_error = 0;    // at the start (e0 or Settings::initial_metric)
  double final_curvature_error = 0;      // at e
  double initial_energy = 0;             // E at the start
  double final_energy = 0;               // E(e)
  bool cetm_accepted = false;            // the final metric came from CETM
  Finisher finisher = Finisher::kNone;   // which step produced e
  // The CETM fallback (Settings::cetm_fallback): NaN / -1 if none was kept. iterate_* describe
  // the last SCP iterate (the lowest-error non-flat one, what a not-flat run returns) when the
  // fallback replaced it; energy_ratio = fallback_energy / iterate_energy.
  int32_t fallback_iteration = -1;  // iteration number of the CETM record that made it
  double fallback_energy = std::numeric_limits<double>::quiet_NaN();  // E of the fallback
  double iterate_energy = std::numeric_limits<double>::quiet_NaN();   // E of the replaced iterate
  double iterate_curvature_error = std::numeric_limits<double>::quiet_NaN();  // and its error
  int32_t endgame_stalls = 0;  // times the endgame stall rule fired
  int32_t cetm_attempts = 0;
  int32_t least_change_attempts =
      0;                           // least-change flattening attempts (Settings::use_least_change)
  int32_t flat_descent_steps = 0;  // accepted flat-descent steps (Settings::flat_descent)
  int32_t floor_polish_steps = 0;  // least-change steps taking the final flat metric to the
                                   // rounding floor (Loop::polish_to_floor)
  double seconds = 0;              // total wall time
  double ipm_seconds = 0;          // time inside ipm::Solver::solve
  double cetm_seconds = 0;         // time inside cetm::solve and least-change flattening
  int32_t ipm_analyses = 0;        // symbolic analyses (1: one solver per run)
  int32_t ipm_iterations = 0;      // IPM iterations over all SCP steps
  SolverEvents events;             // fallbacks used
  double start_scale = 1.0;        // e0 scaled into the bounds (Loop::scale_start_...)
  Eigen::VectorXd e;               // final squared lengths (original units)
  std::vector<Eigen::VectorXd> iterates;  // e_0, e_1, ... if Settings::record_iterates
};

using ProgressCallback = std::function<void(const IterationRecord&)>;

// ‖K(e) − K0‖∞ over the constrained vertices (0 if none). e must be a valid metric.
[[nodiscard]] double curvature_error(const mesh::Topology& topo,
                                     const Eigen::VectorXd& e,
                                     const Eigen::VectorXd& target_curvature,
                                     const std::vector<uint8_t>& constrained);

// Runs SCP from input.e0 (or settings.initial_metric). Errors (Expected) only for invalid settings
// / input (builder validation) or a failed solver setup; outcomes are in Summary::status.
[[nodiscard]] Expected<Summary> minimize(variants::BuilderInput input,
                                         const Settings& settings,
                                         const ProgressCallback& progress = {});

}  // namespace bdflat::scp
