// The least-change finisher of the SCP loop (detail::Loop, loop.h; flatten/least_change.h):
// Gauss–Newton with minimum-norm relative edge changes from e_l to a flat metric, tried before
// SCP steps near the end (Settings::use_least_change), before CETM [CLW16 §8.2]. Invariant: e
// changes only to a flat valid metric inside the bounds whose energy passes
// least_change_max_energy_growth; a flat one inside the bounds that fails only that gate may
// become the fallback (cetm_fallback.cpp), as a CETM one may.
#include <string>

#include "scp/loop.h"

namespace bdflat::scp::detail {

Expected<flatten::Result> Loop::least_change_from(const Eigen::VectorXd& x, bool to_floor) {
  if (!least_change) {
    const auto& in = builder.input();
    auto lc = flatten::LeastChange::create(topo, in.target_curvature, in.constrained);
    if (!lc) return lc.error();  // not expected: the builder validated the sizes
    least_change.emplace(std::move(*lc));
  }
  flatten::Settings fs = s.least_change;
  fs.tol_abs = s.flat_tol_abs;
  fs.polish_to_floor = to_floor;
  auto inside = [&](const Eigen::VectorXd& y) {
    return builder.max_bound_violation(y) <= s.bound_tol_rel;
  };
  return least_change->flatten(x, fs, inside);
}

bool Loop::try_least_change() {
  kernels::Timer t;
  ++sum.least_change_attempts;
  Expected<flatten::Result> res = least_change_from(e);
  IterationRecord rec;
  rec.iteration = sum.iterations + 1;
  rec.kind = Finisher::kLeastChange;
  bool accepted = false;
  if (res) {
    // Its uniform scale of lowest energy inside the bounds, as for CETM (cetm_attempt.cpp).
    if (res->error <= s.flat_tol_abs) res->e *= builder.best_uniform_scale(res->e);
    rec.ipm_iterations = res->iterations;
    rec.flatten_status = res->status;
    rec.curvature_error = res->error;
    rec.energy = builder.energy(res->e);
    if (res->error > s.flat_tol_abs) {
      rec.notes.push_back(res->message);
    } else {  // every trial was inside the bounds (least_change_from)
      accepted = judge_flat_candidate(res->e, res->error, builder.energy(e),
                                      s.least_change_max_energy_growth, rec);
    }
  } else {
    rec.cetm_error = res.error().message;
  }
  rec.step = accepted ? 1.0 : 0.0;
  rec.seconds = t.seconds();
  sum.cetm_seconds += rec.seconds;
  emit(std::move(rec));
  return accepted;
}

// The gate E ≤ 1.01·E(e_l) bounds the loss only where E(e_l) is not above the energy SCP would
// end at. While the energy still falls it is: tests/data/cube (V1) was accepted at E 7.12
// where SCP went on to 6.85 (max √τ +2%), sculpt V2 at 2.339 where SCP ended at 2.256. So the
// attempt runs only once the last accepted SCP step lowered E by less than kSettled of it
// (femur's tail: 0.03% per step).
bool Loop::energy_settled() const {
  constexpr double kSettled = 1e-3;
  double last = -1.0, before = sum.initial_energy;
  for (const IterationRecord& h : sum.history) {
    if (h.is_cetm() || h.step == 0.0) continue;  // accepted SCP / endgame steps only
    if (last >= 0.0) before = last;
    last = h.energy;
  }
  return last >= 0.0 && last >= (1.0 - kSettled) * before;
}

// The final flat metric, taken on to the rounding floor (flatten::Settings::polish_to_floor)
// by least-change steps inside the bounds: its energy moves by ~1e-12, its seams close.
void Loop::polish_to_floor() {
  if (!s.use_least_change || !(err <= s.flat_tol_abs)) return;
  if (timer.seconds() >= s.time_limit_s || (s.should_stop && s.should_stop())) return;
  auto res = least_change_from(e, true);
  if (!res || !(res->error <= err) || res->iterations == 0) return;
  e = std::move(res->e);
  err = res->error;
  sum.floor_polish_steps = res->iterations;
}

bool Loop::try_flat_finishers() {
  if (s.use_least_change && try_least_change()) return true;
  return s.use_cetm && try_cetm();
}

}  // namespace bdflat::scp::detail
