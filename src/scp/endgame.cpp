// The SCP endgame (scp::Settings::endgame_threshold): below the threshold, once CETM
// [CLW16 §8.2] was rejected, the subproblem becomes the minimal-change one
// (variants::BuilderSettings::min_change), a Newton-like step on the linearized curvature
// [§7.1] inside the bounds. Invariant: the endgame builder shares the input and bounds of
// the [CLW16] one, so its points pass the same bound checks in the line search.
#include "scp/loop.h"

namespace bdflat::scp::detail {

void Loop::maybe_start_endgame() {
  if (endgame || endgame_off || !(err < s.endgame_threshold)) return;
  // With CETM: only after it was rejected (an accepted CETM ends the run). Without: as soon
  // as the error is below the threshold (the endgame is then the finisher).
  if (s.use_cetm && sum.cetm_attempts == 0) return;
  if (!end_builder) {
    variants::BuilderSettings bs = builder.settings();
    bs.trust_region = false;
    bs.hard_curvature = false;
    bs.min_change = true;
    auto b = variants::ProblemBuilder::create(builder.input(), bs);
    if (!b || !b->has_min_change()) {  // no constrained vertex: nothing to finish
      endgame_off = true;
      return;
    }
    end_builder.emplace(std::move(*b));
  }
  endgame = true;
  radius = 0.0;  // the endgame step is small by construction: no trust box on top
}

void Loop::stop_endgame(IterationRecord& rec) {
  endgame = false;
  endgame_off = true;
  rec.ipm_status += " (endgame step failed: [CLW16] subproblem for the rest of the run)";
}

}  // namespace bdflat::scp::detail
