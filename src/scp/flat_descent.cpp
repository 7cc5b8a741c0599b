// Flat descent (ours, not [CLW16]'s; detail::Loop, loop.h): the end of a run that did not
// become flat, and with Settings::polish also of one that did (from its flat result). The
// not-flat end's flat candidates are the fallback (a flat CETM or least-change metric
// rejected for its energy, cetm_fallback.cpp) and the conformal flat metric of e0 (CETM from
// the start [SSP08], at its best uniform scale); the lower-energy one is returned, after
// descent steps along flat metrics that lower its energy (a descent from the fallback that
// makes no headway is tried again from the conformal start; the lower end is returned):
//   e* = the SCP subproblem's point at the flat e_l (the [CLW16] soft subproblem with its own
//        proximal weight and a residual floor for λ_l, see kProximalWeight / kResidualFloor),
//   e  = least-change flattening (flatten/) of e_l + s(e* − e_l), s = 1, ½, …, the first that
//        is flat, inside the bounds and of lower energy than e_l.
// The linearized curvature of e* is that of e_l (r_l = 0 up to the floor), so e* moves along
// the tangent of the flat set and the restoration corrects only its O(‖e* − e_l‖²) error.
// Invariant: every metric this file gives e is flat and inside the bounds.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "curvature/curvature.h"
#include "scp/loop.h"

namespace bdflat::scp::detail {
namespace {

// Measured on bff-input/kitten (V1, no cones; conformal start E 131.8, bench/RESULTS.md "Flat
// descent"): with the SCP's proximal weight 3e-4 the steps lowered E by ~4% each (E 41 after
// 30 steps); 3e-5 reached E 8.3 in 18; 1e-4 had E 30.7 against 21.4 at step 5. Without a residual
// floor λ_l = 100·E/1e-12; 1e-3 rad is the λ of an SCP step at 1e-3 rad error.
constexpr double kProximalWeight = 3e-5;
constexpr double kResidualFloor = 1e-3;
constexpr double kSettledGain = 1e-3;  // a step lowering E by less than 0.1% is slow ...
constexpr int32_t kSlowSteps = 2;      // ... and two in a row end the descent
constexpr int32_t kMaxHalvings = 10;   // trials s = 1 ... 2^-10 per step
// A descent from the fallback that lowers E by less than this fraction made no headway: it
// starts again from the conformal start, if that is another metric, and the lower end is kept
// (bff-input/punctured-torus, bench/RESULTS.md "Session 23").
constexpr double kNoHeadway = 1e-2;

}  // namespace

void Loop::keep_conformal_start() {
  kernels::Timer t;
  ++sum.cetm_attempts;
  auto res = cetm::solve(topo, builder.input().e0, cetm_angle_targets(), cetm_settings());
  IterationRecord rec;
  rec.iteration = sum.iterations + 1;
  rec.kind = Finisher::kCetm;
  std::string outcome = "no valid metric";
  if (!res) {
    rec.cetm_error = res.error().message;
  } else {
    rec.ipm_iterations = res->iterations;
    rec.cetm_status = res->status;
    if (curvature::check_metric(topo, res->e)) {
      res->e *= builder.best_uniform_scale(res->e);
      rec.curvature_error = error_of(res->e);
      rec.energy = builder.energy(res->e);
      const bool inside = builder.max_bound_violation(res->e) <= s.bound_tol_rel;
      if (rec.curvature_error <= s.flat_tol_abs && inside) {
        conformal_start = res->e;
        const bool kept = keep_fallback(res->e, rec.energy, rec.iteration, Finisher::kCetm, true);
        outcome = kept ? "flat, kept" : "flat, but the fallback has a lower energy";
      } else {
        outcome = inside ? "not flat" : "leaves the bounds";
      }
    }
  }
  rec.notes.push_back("conformal start from e0: " + outcome);
  rec.seconds = t.seconds();
  sum.cetm_seconds += rec.seconds;
  emit(std::move(rec));
}

std::optional<double> Loop::flat_descent_step() {
  kernels::Timer t;
  IterationRecord rec;
  rec.iteration = ++sum.iterations;
  rec.kind = Finisher::kFlatDescent;
  const double energy_l = builder.energy(e);
  bool accepted = false;
  auto lin = builder.linearize(e);
  // Solved as loosely as an SCP step at 1 rad (Settings::subproblem_tol_max): only a
  // direction is needed, and every trial is restored and checked.
  const ipm::Settings is = subproblem_settings_at(1.0, false);
  rec.ipm_tol = is.tol_gap_rel;
  Expected<ipm::Result> res = make_error(ErrorCode::kInternal, "no subproblem solved");
  if (lin) {
    rec.lambda = lin->lambda;
    res = solver_in(solver, is).solve(builder.problem());
  }
  if (res) {
    sum.ipm_seconds += res->timings.total_s;
    sum.ipm_analyses += res->timings.analyses;
    sum.ipm_iterations += res->iterations;
    rec.ipm_iterations = res->iterations;
    rec.ipm_status = res->status;
  } else {
    rec.notes.push_back(res.error().message);
  }
  rec.energy = energy_l;
  if (res && usable(*res, is)) {
    const Eigen::VectorXd e_star = into_bounds(builder.edge_lengths(res->x), rec);
    double step_len = 1.0;
    for (int32_t k = 0; k <= kMaxHalvings && !accepted; ++k, step_len *= 0.5) {
      const Eigen::VectorXd trial = e + step_len * (e_star - e);
      if (!curvature::check_metric(topo, trial) ||
          builder.max_bound_violation(trial) > s.bound_tol_rel) {
        continue;
      }
      auto r = least_change_from(trial);  // its trials stay inside the bounds
      if (!r || !(r->error <= s.flat_tol_abs)) continue;
      const double energy_r = builder.energy(r->e);
      if (energy_r < energy_l) {
        e = r->e;
        err = r->error;
        rec.energy = energy_r;
        rec.step = step_len;
        rec.halvings = k;
        accepted = true;
        if (s.record_iterates) sum.iterates.push_back(e);
      }
    }
  }
  if (!accepted) rec.notes.emplace_back("no trial lowered the energy: descent ends");
  rec.curvature_error = err;
  rec.seconds = t.seconds();
  const double energy = rec.energy;
  emit(std::move(rec));
  if (!accepted) return std::nullopt;
  return energy;
}

bool Loop::descent_budget() const {
  return sum.iterations < s.max_iterations && timer.seconds() < s.time_limit_s &&
         !(s.should_stop && s.should_stop());
}

void Loop::finish_not_flat() {
  if (sum.reason == StopReason::kStopped) return;
  if (sum.status == Status::kFlat) {
    if (s.polish) sum.flat_descent_steps = descend_along_flat();
    return;
  }
  if (s.flat_descent && descent_budget()) keep_conformal_start();
  use_fallback_if_not_flat();
  if (!s.flat_descent || sum.status != Status::kFlat) return;
  const double energy_start = builder.energy(e);
  sum.flat_descent_steps = descend_along_flat();
  if (fallback_conformal || conformal_start.size() == 0 || !descent_budget() ||
      !(builder.energy(e) > (1.0 - kNoHeadway) * energy_start)) {
    return;
  }
  // No headway from the fallback (kNoHeadway): the conformal start's descent, kept if lower.
  const Eigen::VectorXd e_first = e;
  const double err_first = err, energy_first = builder.energy(e);
  const Finisher finisher_first = sum.finisher;
  std::string message = sum.message + "; no headway, so the descent starts again from the " +
                        "conformal start (E " + fmt(builder.energy(conformal_start)) + ")";
  e = conformal_start;
  err = error_of(e);
  sum.message.clear();
  const int32_t steps = descend_along_flat();
  const bool lower = builder.energy(e) < energy_first;  // never without a step (E_conformal >=
                                                        // E_fallback >= energy_first)
  sum.message =
      message + sum.message +
      (lower ? ": its end is returned" : ": not lower, the first descent's end is returned");
  if (lower) {
    sum.flat_descent_steps = steps;  // the returned metric's descent
    return;
  }
  e = e_first;
  err = err_first;
  sum.finisher = finisher_first;
}

int32_t Loop::descend_along_flat() {
  // The SCP subproblems are done: free the endgame's solver; the [CLW16] builder takes the
  // descent's weights (same pattern, so the run's solver and its analysis serve it).
  leave_endgame();
  phase = Phase::kFlatDescent;
  (void)builder.set_edge_proximal_scale({});  // the SCP's local damping ends here (all 1)
  if (!builder.set_step_weights(kProximalWeight, kResidualFloor)) return 0;
  const double energy_start = builder.energy(e);
  double energy = energy_start;
  int32_t steps = 0, slow = 0;
  while (descent_budget()) {
    const std::optional<double> after = flat_descent_step();
    if (!after) break;
    ++steps;
    slow = *after > (1.0 - kSettledGain) * energy ? slow + 1 : 0;
    energy = *after;
    if (slow >= kSlowSteps) break;
  }
  if (steps == 0) return 0;
  sum.finisher = Finisher::kFlatDescent;
  sum.message += "; then " + std::to_string(steps) + " flat-descent steps: E " + fmt(energy_start) +
                 " -> " + fmt(energy);
  return steps;
}

}  // namespace bdflat::scp::detail
