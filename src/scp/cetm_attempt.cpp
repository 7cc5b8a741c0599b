// The CETM finisher of the SCP loop (detail::Loop, loop.h) [CLW16 §8.2; SSP08]: its gates
// and one attempt from e_l. Invariant: e changes only to a flat valid metric inside the
// bounds whose energy passes cetm_max_energy_growth; a flat one inside the bounds that fails
// only that gate may become the fallback (cetm_fallback.cpp).
#include <algorithm>
#include <cmath>
#include <string>

#include "curvature/curvature.h"
#include "scp/loop.h"

namespace bdflat::scp::detail {

Eigen::VectorXd Loop::cetm_angle_targets() const {
  const auto& in = builder.input();
  Eigen::VectorXd theta = curvature::flat_angle_sums(topo) - in.target_curvature;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (!in.constrained[static_cast<size_t>(v)]) theta[v] = std::nan("");
  }
  return theta;
}

cetm::Settings Loop::cetm_settings() const {
  cetm::Settings c = s.cetm;
  c.tol_angle_floor = std::min(c.tol_angle_floor, s.flat_tol_abs);  // a stricter flat test
  c.should_stop = [this] {
    return timer.seconds() >= s.time_limit_s || (s.should_stop && s.should_stop());
  };
  return c;
}

// One CETM attempt from e_l [§8.2]; true if its flat metric was accepted.
bool Loop::try_cetm() {
  kernels::Timer t;
  ++sum.cetm_attempts;
  auto res = cetm::solve(topo, e, cetm_angle_targets(), cetm_settings());
  IterationRecord rec;
  rec.iteration = sum.iterations + 1;
  rec.kind = Finisher::kCetm;
  bool accepted = false;
  if (res) {
    rec.ipm_iterations = res->iterations;
    rec.cetm_status = res->status;
    if (curvature::check_metric(topo, res->e)) {
      // A uniform scale keeps the metric flat and K unchanged [§7.1], but CETM's gauge (u = 0
      // at a pinned vertex or on the boundary [SSP08]) sets it arbitrarily: take the one of
      // lowest energy that keeps σa, σb inside their bounds (e.g. V4's σb ≥ 1), if any.
      res->e *= builder.best_uniform_scale(res->e);
      const double err_c = error_of(res->e);
      const bool in_bounds = builder.max_bound_violation(res->e) <= s.bound_tol_rel;
      rec.curvature_error = err_c;
      rec.energy = builder.energy(res->e);
      if (!in_bounds) {
        rec.notes.emplace_back("leaves the bounds: rejected");
      } else {
        const double energy_l = std::max(builder.energy(e), builder.settings().energy_floor);
        accepted = judge_flat_candidate(res->e, err_c, energy_l, s.cetm_max_energy_growth, rec);
      }
    }
  } else {
    rec.cetm_error = res.error().message;
  }
  rec.step = accepted ? 1.0 : 0.0;
  rec.seconds = t.seconds();
  sum.cetm_seconds += rec.seconds;
  sum.cetm_accepted = accepted;
  emit(std::move(rec));
  return accepted;
}

bool Loop::try_finishers() {
  const IterationRecord* last = sum.history.empty() ? nullptr : &sum.history.back();
  const bool stalled =
      last != nullptr && !last->is_cetm() && last->step > 0.0 && last->step <= s.cetm_stall_step;
  // Least change needs an accepted SCP step (energy_settled), so never at iteration 0.
  if (s.use_least_change && err < least_change_gate && energy_settled()) {
    if (try_least_change()) return true;
    least_change_gate = err;  // again once an SCP step has lowered the error
  }
  if (s.use_cetm && (err < cetm_gate || (stalled && err < stall_gate))) {
    if (try_cetm()) return true;
    cetm_gate = stall_gate = err * s.cetm_retry_factor;
  }
  maybe_start_endgame();
  return false;
}

}  // namespace bdflat::scp::detail
