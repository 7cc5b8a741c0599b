// scp::Status / StopReason names and scp::Settings::validate() [CLW16 §7.2]: the first bad
// field is named in the error. Invariant: every enumerator has a name (no default case).
#include <cmath>
#include <string>

#include "scp/scp.h"

namespace bdflat::scp {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kFlat:
      return "flat";
    case Status::kNotFlat:
      return "not_flat";
    case Status::kError:
      return "error";
  }
  return "?";
}

const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::kFlat:
      return "flat";
    case StopReason::kMaxIterations:
      return "max_iterations";
    case StopReason::kTimeLimit:
      return "time_limit";
    case StopReason::kNoProgress:
      return "no_progress";
    case StopReason::kSolverFailure:
      return "solver_failure";
    case StopReason::kStalled:
      return "stalled";
    case StopReason::kStopped:
      return "stopped";
  }
  return "?";
}

const char* to_string(Finisher f) noexcept {
  switch (f) {
    case Finisher::kNone:
      return "none";
    case Finisher::kStart:
      return "start";
    case Finisher::kScp:
      return "scp";
    case Finisher::kEndgame:
      return "endgame";
    case Finisher::kCetm:
      return "cetm";
    case Finisher::kLeastChange:
      return "least_change";
    case Finisher::kCetmFallback:
      return "cetm_fallback";
    case Finisher::kFlatDescent:
      return "flat_descent";
  }
  return "?";
}

bdflat::Status Settings::validate() const {
  auto bad = [](const std::string& m) { return make_error(ErrorCode::kInvalidArgument, m); };
  if (max_iterations < 0) return bad("scp.max_iterations must be >= 0");
  if (!(time_limit_s > 0.0)) return bad("scp.time_limit_s must be > 0");
  if (!(flat_tol_abs > 0.0) || !std::isfinite(flat_tol_abs))
    return bad("scp.flat_tol_abs must be > 0");
  if (max_halvings < 0 || max_halvings > 60) return bad("scp.max_halvings must be in [0, 60]");
  if (!(cetm_threshold > 0.0)) return bad("scp.cetm_threshold must be > 0");
  if (!(cetm_retry_factor > 0.0 && cetm_retry_factor < 1.0)) {
    return bad("scp.cetm_retry_factor must be in (0, 1)");
  }
  if (!(bound_tol_rel >= 0.0)) return bad("scp.bound_tol_rel must be >= 0");
  if (!(subproblem_tol_max > 0.0 && subproblem_tol_max <= 0.1)) {
    return bad("scp.subproblem_tol_max must be in (0, 0.1]");
  }
  if (!(subproblem_tol_factor >= 0.0) || !std::isfinite(subproblem_tol_factor)) {
    return bad("scp.subproblem_tol_factor must be >= 0 and finite");
  }
  if (subproblem_max_iter < 0) return bad("scp.subproblem_max_iter must be >= 0");
  if (!(ipm_warm_start >= 0.0 && ipm_warm_start < 1.0)) {
    return bad("scp.ipm_warm_start must be in [0, 1)");
  }
  if (!(cetm_max_energy_growth > 0.0)) return bad("scp.cetm_max_energy_growth must be > 0");
  if (!(cetm_stall_step > 0.0 && cetm_stall_step <= 1.0)) {
    return bad("scp.cetm_stall_step must be in (0, 1]");
  }
  if (!(cetm_threshold_rel > 0.0)) return bad("scp.cetm_threshold_rel must be > 0");
  if (!(endgame_threshold >= 0.0)) return bad("scp.endgame_threshold must be >= 0 (0: off)");
  if (endgame_stall_steps < 0) return bad("scp.endgame_stall_steps must be >= 0 (0: off)");
  if (!(endgame_stall_fraction > 0.0 && endgame_stall_fraction < 1.0)) {
    return bad("scp.endgame_stall_fraction must be in (0, 1)");
  }
  if (auto st = builder.validate(); !st) return st;
  if (auto st = ipm.validate(); !st) return bad("scp.ipm: " + st.error().message);
  if (auto st = cetm.validate(); !st) return bad("scp.cetm: " + st.error().message);
  if (!(least_change_max_energy_growth > 0.0)) {
    return bad("scp.least_change_max_energy_growth must be > 0");
  }
  if (auto st = least_change.validate(); !st) {
    return bad("scp.least_change: " + st.error().message);
  }
  return ok();
}

}  // namespace bdflat::scp
