// The SCP endgame (scp::Settings::endgame_threshold): below the threshold, once CETM
// [CLW16 §8.2] was rejected, the subproblem becomes the minimal-change one
// (variants::BuilderSettings::min_change), a Newton-like step on the linearized curvature
// [§7.1] inside the bounds. Invariant: the endgame builder shares the input and bounds of
// the [CLW16] one, so its points pass the same bound checks in the line search.
// The stall rule (Settings::endgame_stall_steps) ends an endgame that no longer makes progress.
#include <string>

#include "scp/loop.h"

namespace bdflat::scp::detail {

void Loop::maybe_start_endgame() {
  if (phase != Phase::kScp || !(err < s.endgame_threshold)) return;
  // With CETM: only after it was rejected (an accepted CETM ends the run). Without: as soon
  // as the error is below the threshold (the endgame is then the finisher).
  if ((s.use_cetm || s.use_least_change) && sum.cetm_attempts + sum.least_change_attempts == 0) {
    return;
  }
  if (!end_builder) {
    variants::BuilderSettings bs = builder.settings();
    bs.hard_curvature = false;
    bs.min_change = true;
    bs.proximal_weight = 0.0;  // the min-change objective has its own change term
    auto b = variants::ProblemBuilder::create(builder.input(), bs);
    if (!b || !b->has_min_change()) {  // no constrained vertex: nothing to finish
      phase = Phase::kScpAfterEndgame;
      return;
    }
    end_builder.emplace(std::move(*b));
  }
  phase = Phase::kEndgame;
  slow_steps = 0;
  // The [CLW16] subproblem's solvers are idle while the endgame runs: free their factors
  // (common-3d-test-models/igea, 269K faces: peak 4.26 GB with both kept). Returning to them
  // after a failed or stalled endgame costs one more symbolic analysis.
  solver.reset();
  fallback_solver.reset();
}

void Loop::leave_endgame() {
  phase = Phase::kScpAfterEndgame;  // for the rest of the run: its solver and builder are freed
  end_solver.reset();
  end_builder.reset();
  // A warm start kept from an endgame subproblem must not outlive its builder and solver
  // (a later object at the same address would take it).
  warm.reset();
  warm_builder = nullptr;
  warm_solver = nullptr;
}

void Loop::stop_endgame(IterationRecord& rec) {
  leave_endgame();
  rec.notes.emplace_back("endgame step failed: [CLW16] subproblem for the rest of the run");
}

// A step is slow if err > (1 − f)·err_prev; k slow steps in a row are a stall.
void Loop::count_slow_step(double err_prev, IterationRecord& rec) {
  if (s.endgame_stall_steps == 0 || !(phase == Phase::kEndgame || phase == Phase::kScpAfterStall)) {
    return;
  }
  const bool slow = err > (1.0 - s.endgame_stall_fraction) * err_prev;
  slow_steps = slow ? slow_steps + 1 : 0;
  if (slow_steps < s.endgame_stall_steps) return;
  rec.stalled = true;
  rec.notes.push_back("stalled: " + std::to_string(slow_steps) +
                      " steps in a row each lowered the error by < " +
                      fmt(100.0 * s.endgame_stall_fraction) + "%");
}

bool Loop::on_stall() {
  slow_steps = 0;
  if (err <= s.flat_tol_abs) return true;  // the loop stops as flat
  const std::string where = "iteration " + std::to_string(sum.iterations) + " (error " + fmt(err) +
                            ", " + std::to_string(s.endgame_stall_steps) + " steps each < " +
                            fmt(100.0 * s.endgame_stall_fraction) + "%)";
  if (phase != Phase::kEndgame) {  // the [CLW16] steps after a stalled endgame
    sum.reason = StopReason::kStalled;
    sum.message = "stalled at " + where + " after the endgame had stalled";
    return false;
  }
  ++sum.endgame_stalls;
  leave_endgame();
  // One more CETM attempt from the stalled metric (~1 s vs 15-25 s per endgame step on 30K
  // faces): accepted, or flat inside the bounds with a (maybe lower-energy) fallback.
  if (s.use_cetm || s.use_least_change) {
    if (try_flat_finishers()) return true;
    cetm_gate = stall_gate = err * s.cetm_retry_factor;  // as after any failed attempt
  }
  if (fallback_e.size() > 0) {
    sum.reason = StopReason::kStalled;
    sum.message = "endgame stalled at " + where;
    return false;
  }
  phase = Phase::kScpAfterStall;  // no fallback: [CLW16] steps, watched by the same rule
  return true;
}

}  // namespace bdflat::scp::detail
