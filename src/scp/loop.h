// detail::Loop: the state and the named steps of one scp::minimize() run [CLW16 §7.2, §8.2],
// shared by loop.cpp (subproblem, line search, KKT fallback), cetm_attempt.cpp
// (the CETM finisher) and scp.cpp (the driver). Internal: not installed.
// Invariant: e is always a valid metric inside the bounds; err = ‖K(e) − K0‖∞.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "ipm/solver.h"
#include "kernels/timer.h"
#include "scp/scp.h"

namespace bdflat::scp::detail {

std::string fmt(double x);  // "%.3g"

// The phase of the outer loop. SCP steps solve the [CLW16] subproblem except in kEndgame (the
// minimal-change one, endgame.cpp); the finishers (CETM, least change) are tried before a step
// in every SCP phase; kFlatDescent follows a run that ended not flat, or with Settings::polish
// a flat one (flat_descent.cpp).
enum class Phase {
  kScp,              // [CLW16] steps; the endgame may start (maybe_start_endgame)
  kEndgame,          // minimal-change steps, watched by the stall rule
  kScpAfterEndgame,  // [CLW16] steps for the rest of the run: an endgame step failed (or the
                     // endgame has nothing to finish)
  kScpAfterStall,    // [CLW16] steps after a stalled endgame with no fallback, watched by the
                     // same stall rule
  kFlatDescent,      // descent steps along flat metrics (finish_not_flat)
};

struct Loop {
  // The run's fixed context and its start e_0; every other member starts at its default below.
  Loop(const Settings& settings,
       variants::ProblemBuilder& problem_builder,
       const ProgressCallback& progress_callback,
       Summary& summary,
       const kernels::Timer& run_timer,
       Eigen::VectorXd start)
      : s(settings),
        builder(problem_builder),
        progress(progress_callback),
        sum(summary),
        topo(*problem_builder.input().topology),
        timer(run_timer),
        e(std::move(start)) {}

  const Settings& s;
  variants::ProblemBuilder& builder;
  const ProgressCallback& progress;
  Summary& sum;
  const mesh::Topology& topo;
  const kernels::Timer& timer;        // started with minimize(): the time budget
  Eigen::VectorXd e;                  // current iterate e_l
  double err = 0.0;                   // ‖K(e_l) − K0‖∞
  std::optional<ipm::Solver> solver;  // one solver for the run: one symbolic analysis
  Eigen::VectorXd anchor;  // a point strictly inside the bounds (c·e0), empty if none known
  std::optional<ipm::Solver> fallback_solver;  // the other KKT path (Settings::kkt_fallback)
  // Settings::ipm_warm_start: the last usable subproblem result, its builder and solver.
  std::optional<ipm::Result> warm;
  const variants::ProblemBuilder* warm_builder = nullptr;
  const ipm::Solver* warm_solver = nullptr;
  double cetm_gate = 0.0;   // CETM below this error: min(1°, 5% of the initial) [§8.2]
  double stall_gate = 0.0;  // ... or below this once SCP stalls (Settings::cetm_stall_step)
  // Least-change flattening below this error (Settings::use_least_change): cetm_threshold_rel
  // × the initial error, then the error of the last failed attempt.
  double least_change_gate = std::numeric_limits<double>::infinity();
  std::optional<flatten::LeastChange> least_change;  // its system: one analysis per run
  Phase phase = Phase::kScp;
  std::optional<variants::ProblemBuilder> end_builder;  // the min-change subproblem
  std::optional<ipm::Solver> end_solver;                // its solver (its own analysis)
  Finisher fallback_from = Finisher::kCetm;             // the finisher that made fallback_e
  bool fallback_conformal = false;  // fallback_e is the conformal start (keep_conformal_start)
  Eigen::VectorXd conformal_start;  // keep_conformal_start's flat metric inside the bounds
  Eigen::VectorXd fallback_e;       // flat CETM metric rejected only for energy (empty: none);
                                    // its energy and iteration: sum.fallback_energy / _iteration
  int32_t slow_steps = 0;           // consecutive slow steps (Settings::endgame_stall_steps)
  Finisher last_step = Finisher::kStart;  // what produced e so far
  Eigen::VectorXd damping;  // per-edge proximal multipliers c_e (local_damping.h; empty: 1)
  int32_t short_steps = 0;  // accepted [CLW16] steps in a row <= kShortStep (local_damping.h)

  // Switches the endgame on if its gate holds (endgame.cpp): error below
  // Settings::endgame_threshold and CETM rejected (or CETM off).
  void maybe_start_endgame();
  // After an endgame step without an accepted point: back to the [CLW16] subproblem.
  void stop_endgame(IterationRecord& rec);
  // Endgame off for the rest of the run; its solver and builder are freed.
  void leave_endgame();

  // Endgame stall rule (Settings::endgame_stall_steps), after an accepted step from err_prev
  // (endgame.cpp): counts slow steps of the endgame (or of the [CLW16] steps after a stalled
  // endgame) and marks rec.stalled once there are k in a row.
  void count_slow_step(double err_prev, IterationRecord& rec);
  // After a stalled step: finish with the fallback, or try CETM once more, or hand over to the
  // [CLW16] subproblem; false (with sum.reason / message) if the run stops.
  bool on_stall();

  // A finisher's candidate x inside the bounds with error err_x and energy rec.energy (rec.kind:
  // kCetm or kLeastChange): accepted (e := x) if flat with E <= growth × energy_l (the
  // iterate's, floored for CETM); a flat one rejected only for its energy may become the
  // fallback (keep_fallback). Notes the outcome in rec; true if accepted (cetm_fallback.cpp).
  bool judge_flat_candidate(
      const Eigen::VectorXd& x, double err_x, double energy_l, double growth, IterationRecord& rec);
  // The last accepted SCP step lowered the energy by less than 0.1% (least_change_attempt.cpp).
  [[nodiscard]] bool energy_settled() const;
  // Keeps a flat metric x inside the bounds rejected only by the energy gate as the fallback if
  // it has the lowest energy so far (Settings::cetm_fallback).
  // `from`: the finisher that made x (kCetm or kLeastChange), named in the run's message.
  // `conformal`: x is the conformal start (keep_conformal_start). True if x became the fallback.
  bool keep_fallback(const Eigen::VectorXd& x,
                     double energy,
                     int32_t iteration,
                     Finisher from,
                     bool conformal = false);
  // At the end of a run that is not flat: e := the fallback, status flat (Summary::finisher
  // kCetmFallback), with the replaced iterate's energy in the summary and a progress record.
  void use_fallback_if_not_flat();

  // ipm::Settings of SCP step l: tol_l (see Settings::subproblem_tol_max; s.ipm's own
  // tolerances if `exact`), the iteration cap and the remaining wall-clock budget, so
  // --time-limit also stops inside an SOCP.
  ipm::Settings subproblem_settings(bool exact) const;
  // The same for a curvature error of err_level instead of err.
  ipm::Settings subproblem_settings_at(double err_level, bool exact) const;

  // The run's solver with the stopping rules of `is` (accuracy level, remaining time): the
  // symbolic analysis of the first subproblem is reused by every later one.
  ipm::Solver& solver_for(const ipm::Settings& is);

  // The solver in `slot`, created with `is` or given its stopping rules. Made anew when `is`
  // asks for another KKT path than the slot's solver uses (set_stopping_rules keeps the path):
  // the fallback slot serves both directions of a switch.
  static ipm::Solver& solver_in(std::optional<ipm::Solver>& slot, const ipm::Settings& is);

  // The subproblem builder: the minimal-change one in the endgame, else the [CLW16] one.
  variants::ProblemBuilder& sub();

  // A loose solve may leave e* slightly outside the bounds (by ~ its feasibility tolerance),
  // or, rarely, with a triangle whose lengths just fail the triangle inequality (violation
  // +inf; e.g. penner-closed-myles/helmet in V1).
  // The bounded set is convex [§4.2]: move e* toward the interior anchor to the last point
  // of the segment inside the bounds (bisection on θ in anchor + θ(e* − anchor)), so every
  // trial point of the line search can be inside. Without an anchor e* is returned as is
  // and the line search's bound check rejects what is outside.
  Eigen::VectorXd into_bounds(const Eigen::VectorXd& e_star, IterationRecord& rec) const;

  double error_of(const Eigen::VectorXd& x) const;

  void emit(IterationRecord rec);

  // The finisher's turn before an SCP step: CETM below cetm_gate, or below stall_gate once
  // SCP stalls (the last accepted SCP step <= cetm_stall_step). A failed attempt lowers both
  // gates to cetm_retry_factor × the error. True if e changed.
  bool try_finishers();

  // CETM's target angle sums [§8.2]: 2π − K0 at the constrained vertices, NaN (free) elsewhere.
  Eigen::VectorXd cetm_angle_targets() const;
  // Settings::cetm with should_stop = the run's time limit or its cancel hook.
  cetm::Settings cetm_settings() const;
  // One CETM attempt from e_l [§8.2]; true if its flat metric was accepted.
  bool try_cetm();
  // One least-change flattening from e_l (least_change_attempt.cpp); true if accepted.
  bool try_least_change();
  // Least-change flattening from the valid metric x (flatten_status, e, error in the result):
  // tol_abs = flat_tol_abs, every trial inside the bounds; the system is created on first use
  // (one symbolic analysis per run); `to_floor`: flatten::Settings::polish_to_floor.
  Expected<flatten::Result> least_change_from(const Eigen::VectorXd& x, bool to_floor = false);
  // A flat e taken on to the rounding floor by least-change steps inside the bounds
  // (least_change_attempt.cpp); sets Summary::floor_polish_steps.
  void polish_to_floor();

  // The end of a run that is not flat (flat_descent.cpp): with Settings::flat_descent, the
  // conformal flat metric of e0 joins the fallback candidates (keep_conformal_start), the
  // lowest-energy one is returned (use_fallback_if_not_flat) and flat-descent steps lower its
  // energy; without it, only the fallback. A flat run only descends, with Settings::polish;
  // a cancelled run is left as it is.
  void finish_not_flat();
  // CETM from e0 at its best uniform scale, kept as the fallback if flat, inside the bounds and
  // of lower energy (a record either way).
  void keep_conformal_start();
  // One descent step along flat metrics from the flat e (flat_descent.cpp): E(e) after an
  // accepted step, nothing if no trial lowered the energy.
  std::optional<double> flat_descent_step();
  // Flat-descent steps from the flat e until they settle or the limits (flat_descent.cpp);
  // the number of accepted steps.
  int32_t descend_along_flat();
  // Iterations, time and the cancel hook leave room for another descent step.
  [[nodiscard]] bool descent_budget() const;
  // Least-change flattening (if on), then CETM; true if either was accepted.
  bool try_flat_finishers();

  // Infeasibility certificates are not points; any other outcome returns the best iterate,
  // which is tried like a solution (a numerical error late in the IPM often leaves a good
  // point, and a loose or capped solve is still a descent direction). Bounds are re-checked
  // on every trial, so a poor point cannot leave the set. An unconverged point is used only
  // if it is primal feasible to the reduced tolerance and its duality gap is within 1%
  // (else it may be far outside the cones: garbage).
  static bool usable(const ipm::Result& r, const ipm::Settings& is);

  // Halving line search [§7.2]: e_l + s(e* − e_l), s = 1, ½, ¼, …, the first trial that is a
  // metric inside the bounds and lowers ‖K − K0‖∞. Returns whether a step was accepted.
  // (Measured and dropped: halving on while the error falls and taking the best s gives
  // 2x fewer SCP iterations but up to 2% higher max √τ: the slow phase is where E drops.)
  bool line_search(const Eigen::VectorXd& e_star, IterationRecord& rec);

  // Solves subproblem b with `solver` at settings `is` and, if the result is usable, runs the
  // line search from its (bounds-pulled) point; accounting into sum / rec.
  bdflat::Status solve_and_search(ipm::Solver& with,
                                  const ipm::Settings& is,
                                  variants::ProblemBuilder& b,
                                  Expected<ipm::Result>& res,
                                  IterationRecord& rec,
                                  bool& use,
                                  bool& accepted);

  // After a [CLW16] subproblem's point e_star from an iterate with error err_l and its line
  // search (rec.step if accepted): the local damping update (local_damping.h) of the builder's
  // proximal weights, once the steps have become short.
  void update_local_damping(double err_l,
                            const Eigen::VectorXd& e_star,
                            bool accepted,
                            const IterationRecord& rec);

  // One SCP iteration. Returns false with sum.reason / message set when it cannot go on.
  Expected<bool> step();

  // c·e0 strictly inside every bound, c from the uniform-scale range of e0 [§7.1]; empty
  // if there is none (e.g. per-face bounds that no single scale satisfies).
  void find_anchor();
  // Whether any face has a distortion bound (the variant's or the user's).
  [[nodiscard]] bool any_bound() const;
  // Every iterate is bounded distortion [§7.2]: a start outside the bounds (e.g. a max σ
  // below 1 for the input metric) becomes the uniform scale of it nearest to 1 inside them,
  // which has the same curvature [§7.1] (Summary::start_scale). No-op if e is inside or no
  // single scale fits (per-face bounds); the line search then rejects points outside.
  void scale_start_into_bounds();
};

}  // namespace bdflat::scp::detail
