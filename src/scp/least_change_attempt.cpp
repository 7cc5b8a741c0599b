// The least-change finisher of the SCP loop (detail::Loop, loop.h; flatten/least_change.h):
// Gauss–Newton with minimum-norm relative edge changes from e_l to a flat metric, tried at the
// CETM gates before CETM [CLW16 §8.2]. Invariant: e changes only to a flat valid metric inside
// the bounds whose energy passes cetm_max_energy_growth; a flat one inside the bounds that
// fails only that gate may become the fallback (cetm_fallback.cpp), as a CETM one may.
#include <string>

#include "scp/loop.h"

namespace bdflat::scp::detail {

bool Loop::try_least_change() {
  kernels::Timer t;
  const auto& in = builder.input();
  ++sum.least_change_attempts;
  flatten::Settings fs = s.least_change;
  fs.tol_abs = s.flat_tol_abs;
  auto inside = [&](const Eigen::VectorXd& x) {
    return builder.max_bound_violation(x) <= s.bound_tol_rel;
  };
  Expected<flatten::Result> res = make_error(ErrorCode::kInternal, "no least-change system");
  if (!least_change) {
    auto lc = flatten::LeastChange::create(topo, in.target_curvature, in.constrained);
    if (lc) {
      least_change.emplace(std::move(*lc));
    } else {
      res = lc.error();  // not expected: the builder validated the sizes
    }
  }
  if (least_change) res = least_change->flatten(e, fs, inside);
  IterationRecord rec;
  rec.iteration = sum.iterations + 1;
  rec.kind = Finisher::kLeastChange;
  bool accepted = false;
  if (res) {
    rec.ipm_iterations = res->iterations;
    rec.flatten_status = res->status;
    rec.curvature_error = res->error;
    rec.energy = builder.energy(res->e);
    if (res->error > s.flat_tol_abs) {
      rec.notes.push_back(res->message);
    } else {  // every trial was inside the bounds (`inside`)
      accepted = judge_flat_candidate(res->e, res->error, s.least_change_max_energy_growth, rec);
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

bool Loop::try_flat_finishers() {
  if (s.use_least_change && try_least_change()) return true;
  return s.use_cetm && try_cetm();
}

}  // namespace bdflat::scp::detail
