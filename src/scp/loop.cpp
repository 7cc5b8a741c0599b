// The SCP step of [CLW16 §7.2] (detail::Loop, loop.h): subproblem settings and solvers, the
// bounds pull of a loose e*, the halving line search and the KKT fallback. Invariant: an accepted
// iterate is a valid metric inside the bounds with a lower ‖K − K0‖∞.
#include "scp/loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "curvature/curvature.h"
#include "ipm/cbf.h"

namespace bdflat::scp::detail {

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// ipm::Settings of SCP step l: tol_l (see Settings::subproblem_tol_max; s.ipm's own
// tolerances if `exact`), the iteration cap and the remaining wall-clock budget, so
// --time-limit also stops inside an SOCP.
ipm::Settings Loop::subproblem_settings(bool exact) const {
  return subproblem_settings_at(err, exact);
}

ipm::Settings Loop::subproblem_settings_at(double err_level, bool exact) const {
  ipm::Settings is = s.ipm;
  if (s.should_stop) is.should_stop = s.should_stop;
  const double tight = std::max({is.tol_gap_rel, is.tol_gap_abs, is.tol_feas});
  double tol = exact ? tight
                     : std::clamp(s.subproblem_tol_factor * err_level, tight,
                                  std::max(tight, s.subproblem_tol_max));
  if (tol > tight) {
    tol = std::min(std::pow(10.0, std::ceil(std::log10(tol) - 1e-9)), s.subproblem_tol_max);
    is.tol_gap_abs = std::max(is.tol_gap_abs, tol);
    is.tol_gap_rel = std::max(is.tol_gap_rel, tol);
    is.tol_feas = std::max(is.tol_feas, tol);
    // The reduced ("almost solved") tolerances stay looser than the full ones.
    is.reduced_tol_gap_abs = std::max(is.reduced_tol_gap_abs, 10.0 * tol);
    is.reduced_tol_gap_rel = std::max(is.reduced_tol_gap_rel, 10.0 * tol);
    is.reduced_tol_feas = std::max(is.reduced_tol_feas, 10.0 * tol);
  }
  if (s.subproblem_max_iter > 0) is.max_iter = std::min(is.max_iter, s.subproblem_max_iter);
  if (std::isfinite(s.time_limit_s)) {
    is.time_limit_s = std::min(is.time_limit_s, std::max(1e-3, s.time_limit_s - timer.seconds()));
  }
  return is;
}

// The run's solver with the stopping rules of `is` (accuracy level, remaining time): the
// symbolic analysis of the first subproblem is reused by every later one.
ipm::Solver& Loop::solver_for(const ipm::Settings& is) {
  if (phase == Phase::kEndgame) return solver_in(end_solver, is);
  return solver_in(solver, is);
}

// The solver in `slot`, created with `is` or given its stopping rules.
ipm::Solver& Loop::solver_in(std::optional<ipm::Solver>& slot, const ipm::Settings& is) {
  if (!slot || slot->settings().kkt_method != is.kkt_method) {
    slot.emplace(is);
  } else {
    (void)slot->set_stopping_rules(is);  // `is` derives from the validated s.ipm
  }
  return *slot;
}

// The subproblem builder: the minimal-change one in the endgame, else the [CLW16] one.
variants::ProblemBuilder& Loop::sub() { return phase == Phase::kEndgame ? *end_builder : builder; }

// A loose solve may leave e* slightly outside the bounds (by ~ its feasibility tolerance),
// or, rarely, with a triangle whose lengths just fail the triangle inequality (violation
// +inf; e.g. penner-closed-myles/helmet in V1).
// The bounded set is convex [§4.2]: move e* toward the interior anchor to the last point
// of the segment inside the bounds (bisection on θ in anchor + θ(e* − anchor)), so every
// trial point of the line search can be inside. Without an anchor e* is returned as is
// and the line search's bound check rejects what is outside.
Eigen::VectorXd Loop::into_bounds(const Eigen::VectorXd& e_star, IterationRecord& rec) const {
  if (builder.max_bound_violation(e_star) <= s.bound_tol_rel) return e_star;
  const Eigen::VectorXd& target = anchor;
  if (target.size() == 0) return e_star;
  double lo = 0.0, hi = 1.0;  // target + lo(e* − target) is inside, hi is outside
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::VectorXd p = target + mid * (e_star - target);
    (builder.max_bound_violation(p) <= 0.0 ? lo : hi) = mid;
  }
  rec.pulled_to_bounds = 1.0 - lo;
  return target + lo * (e_star - target);
}

double Loop::error_of(const Eigen::VectorXd& x) const {
  const auto& in = builder.input();
  return curvature_error(topo, x, in.target_curvature, in.constrained);
}

void Loop::emit(IterationRecord rec) {
  if (progress) progress(rec);
  sum.history.push_back(std::move(rec));
}

// Infeasibility certificates are not points; any other outcome returns the best iterate,
// which is tried like a solution (a numerical error late in the IPM often leaves a good
// point, and a loose or capped solve is still a descent direction). Bounds are re-checked
// on every trial, so a poor point cannot leave the set. An unconverged point is used only
// if it is primal feasible to the reduced tolerance and its duality gap is within 1%
// (else it may be far outside the cones: garbage).
bool Loop::usable(const ipm::Result& r, const ipm::Settings& is) {
  const bool converged = r.status == ipm::Status::kSolved || r.status == ipm::Status::kAlmostSolved;
  const bool near =
      r.pres <= is.reduced_tol_feas && r.gap <= 1e-2 * std::max(1.0, std::abs(r.pcost));
  return r.status != ipm::Status::kPrimalInfeasible && r.status != ipm::Status::kDualInfeasible &&
         (converged || near) && r.x.allFinite();
}

// Halving line search [§7.2]: e_l + s(e* − e_l), s = 1, ½, ¼, …, the first trial that is a
// metric inside the bounds and lowers ‖K − K0‖∞. Returns whether a step was accepted.
// (Measured and dropped: halving on while the error falls and taking the best s gives
// 2x fewer SCP iterations but up to 2% higher max √τ: the slow phase is where E drops.)
bool Loop::line_search(const Eigen::VectorXd& e_star, IterationRecord& rec) {
  double step_len = 1.0;
  for (int32_t k = 0; k <= s.max_halvings; ++k, step_len *= 0.5) {
    const Eigen::VectorXd trial = e + step_len * (e_star - e);
    if (!curvature::check_metric(topo, trial) ||
        builder.max_bound_violation(trial) > s.bound_tol_rel) {
      continue;
    }
    const double err_t = error_of(trial);
    if (err_t < err) {
      e = trial;
      err = err_t;
      rec.step = step_len;
      rec.halvings = k;
      if (s.record_iterates) sum.iterates.push_back(e);
      return true;
    }
  }
  return false;
}

// Solves subproblem b with `solver` at settings `is` and, if the result is usable, runs the
// line search from its (bounds-pulled) point; accounting into sum / rec.
bdflat::Status Loop::solve_and_search(ipm::Solver& with,
                                      const ipm::Settings& is,
                                      variants::ProblemBuilder& b,
                                      Expected<ipm::Result>& res,
                                      IterationRecord& rec,
                                      bool& use,
                                      bool& accepted) {
  if (s.ipm_warm_start > 0 && warm && warm_builder == &b && warm_solver == &with) {
    if (auto st = with.set_warm_start(*warm, s.ipm_warm_start); !st) return st.error();
  }
  res = with.solve(b.problem());
  if (!res) {
    Error failure = res.error();
    if (b.settings().hard_curvature && b.problem().A.rows() > 0) {
      failure.message +=
          " (the hard curvature subproblem, Eq. 12, has one equality row per "
          "constrained vertex; the soft term of §7.2, the default, has none)";
    }
    return failure;
  }
  sum.ipm_seconds += res->timings.total_s;
  sum.ipm_analyses += res->timings.analyses;
  sum.ipm_iterations += res->iterations;
  sum.events.factor_retries += res->factor_retries;
  sum.events.best_iterate_returns += res->best_iterate_returned ? 1 : 0;
  rec.ipm_iterations += res->iterations;
  rec.ipm_status = res->status;
  rec.ipm_tol = is.tol_gap_rel;
  rec.pulled_to_bounds = 0.0;
  use = usable(*res, is);
  if (s.ipm_warm_start > 0 && use) {
    warm = *res;
    warm_builder = &b;
    warm_solver = &with;
  }
  accepted = false;
  if (use) {
    const Eigen::VectorXd raw = b.edge_lengths(res->x);
    const Eigen::VectorXd e_star = into_bounds(raw, rec);
    rec.model_error = b.model_error(e_star);
    const double err_l = err;
    accepted = line_search(e_star, rec);
    if (&b == &builder) update_local_damping(err_l, e_star, accepted, rec);  // not the endgame's
  }
  return ok();
}

// One SCP iteration. Returns false with sum.reason / message set when it cannot go on.
Expected<bool> Loop::step() {
  kernels::Timer t;
  IterationRecord rec;
  rec.iteration = ++sum.iterations;
  variants::ProblemBuilder& b = sub();
  const bool endgame = phase == Phase::kEndgame;
  rec.kind = endgame ? Finisher::kEndgame : Finisher::kScp;
  const double err_prev = err;
  auto lin = b.linearize(e);
  if (!lin) return lin.error();
  rec.lambda = lin->lambda;
  if (!s.dump_cbf_prefix.empty()) {
    const std::string path = s.dump_cbf_prefix + std::to_string(sum.iterations) + ".cbf";
    if (auto st = ipm::write_cbf(b.problem(), path); !st) return st.error();
  }
  // A loose subproblem whose point gives no descent is solved again exactly (once): an
  // inexact direction must not end the run (e.g. helmet's 11π cone, far from flat).
  ipm::Settings is = subproblem_settings(false);
  Expected<ipm::Result> res = make_error(ErrorCode::kInternal, "no subproblem solved");
  bool use = false, accepted = false;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (auto st = solve_and_search(solver_for(is), is, b, res, rec, use, accepted); !st) {
      return st.error();
    }
    const bool loose = is.tol_gap_rel > s.ipm.tol_gap_rel || is.tol_feas > s.ipm.tol_feas;
    if (accepted || !loose || res->status == ipm::Status::kMaxTime) break;
    if (attempt == 0) ++sum.events.exact_resolves;
    is = subproblem_settings(true);
  }
  if (!use && res->status != ipm::Status::kMaxTime && s.kkt_fallback) {
    // The other KKT path, exact, with the full iteration cap (Settings::kkt_fallback).
    ipm::Settings fs = subproblem_settings(true);
    fs.max_iter = s.ipm.max_iter;
    fs.kkt_method = res->kkt_method == ipm::KktMethod::kNormalCholmod
                        ? ipm::KktMethod::kQuasidefiniteSupernodal
                        : ipm::KktMethod::kNormalCholmod;
    if (auto st = solve_and_search(solver_in(fallback_solver, fs), fs, b, res, rec, use, accepted);
        !st) {
      return st.error();
    }
    rec.notes.push_back(std::string("fallback KKT ") + ipm::to_string(fs.kkt_method));
    ++sum.events.kkt_path_switches;
  }
  if (!use) ++sum.events.unusable_subproblems;
  if (accepted) {
    last_step = endgame ? Finisher::kEndgame : Finisher::kScp;
    count_slow_step(err_prev, rec);
  }
  const bool stalled = rec.stalled;
  const bool drop_endgame = endgame && !accepted && res->status != ipm::Status::kMaxTime;
  if (drop_endgame) stop_endgame(rec);
  rec.curvature_error = err;
  rec.energy = builder.energy(e);
  rec.seconds = t.seconds();
  emit(std::move(rec));
  if (res->status == ipm::Status::kMaxTime && !accepted && s.should_stop && s.should_stop()) {
    sum.reason = StopReason::kStopped;
    sum.message = "stopped by should_stop inside SCP iteration " + std::to_string(sum.iterations);
    return false;
  }
  if (res->status == ipm::Status::kMaxTime && !accepted) {
    sum.reason = StopReason::kTimeLimit;
    sum.message = "time limit " + fmt(s.time_limit_s) + " s reached inside SCP iteration " +
                  std::to_string(sum.iterations) + " (IPM " + ipm::to_string(res->status) + ")";
    return false;
  }
  if (drop_endgame) return true;
  if (!use) {
    sum.reason = StopReason::kSolverFailure;
    sum.message = "SCP iteration " + std::to_string(sum.iterations) + ": IPM " +
                  ipm::to_string(res->status) + " (pres " + fmt(res->pres) + ", gap " +
                  fmt(res->gap) + "): " + res->message;
    return false;
  }
  if (!accepted) {
    sum.reason = StopReason::kNoProgress;
    sum.message = "SCP iteration " + std::to_string(sum.iterations) + ": " +
                  std::to_string(s.max_halvings) + " halvings did not lower the curvature error " +
                  fmt(err) + " rad (IPM " + ipm::to_string(res->status) + "): ";
    // Only a bounded run can blame its bounds (V1 without user bounds has none, e.g.
    // penner-closed-myles/helmet's 11π cone stops here, although its shipped layout shows
    // that a flat metric with these angles exists on this triangulation).
    sum.message +=
        any_bound() ? "the distortion bounds are likely too tight for these cones (no metric "
                      "inside them is closer to the cone angles; try looser --max-sigma, "
                      "--min-sigma, --max-k or another --variant)"
                    : "no distortion bound applies: the linearized curvature gives no descent from "
                      "this metric, as near nearly degenerate triangles or with cone angles that "
                      "this triangulation cannot reach (try other cones, --auto-cones, or a finer "
                      "mesh)";
    return false;
  }
  return stalled ? on_stall() : true;
}

bool Loop::any_bound() const {
  const auto& bounds = builder.input().bounds;
  return std::any_of(bounds.begin(), bounds.end(), [](const variants::FaceBounds& b) {
    return b.has_sigma_a() || b.has_sigma_b() || b.has_k();
  });
}

// c·e0 strictly inside every bound, c from the uniform-scale range of e0 [§7.1]; empty
// if there is none (e.g. per-face bounds that no single scale satisfies).
void Loop::find_anchor() {
  const Eigen::VectorXd& e0 = builder.input().e0;
  const auto [lo, hi] = builder.feasible_scale_range(e0);
  if (!(lo < hi)) return;
  double c = 1.0;
  if (lo > 0.0 && std::isfinite(hi)) {
    c = std::sqrt(lo * hi);
  } else if (std::isfinite(hi)) {
    c = std::min(1.0, 0.5 * hi);
  } else if (lo > 0.0) {
    c = std::max(1.0, 2.0 * lo);
  }
  if (builder.max_bound_violation(c * e0) < 0.0) anchor = c * e0;
}

void Loop::scale_start_into_bounds() {
  if (builder.max_bound_violation(e) <= s.bound_tol_rel) return;
  const auto [lo, hi] = builder.feasible_scale_range(e);
  if (!(lo < hi)) return;
  constexpr double kMargin = 1.02;  // strictly inside, by 2% of the scale
  double c = 0.0;
  if (lo * kMargin < hi / kMargin) {
    c = std::clamp(1.0, lo * kMargin, hi / kMargin);
  } else {
    c = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
  }
  if (!(builder.max_bound_violation(c * e) < 0.0)) return;
  e *= c;
  sum.start_scale = c;
}

}  // namespace bdflat::scp::detail
