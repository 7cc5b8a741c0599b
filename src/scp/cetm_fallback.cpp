// The flat fallback of the SCP loop (scp::Settings::cetm_fallback, detail::Loop): a flat CETM
// [CLW16 §8.2] or least-change metric inside the bounds that failed only the energy gate is
// kept (the lowest-energy one) and returned if the run ends not flat. For V4 (min max |η| with σb ≥
// 1 [§6, §8.1]) any flat metric inside the bounds is a valid answer, just not a low-energy one.
// Invariant: fallback_e (energy and iteration in sum.fallback_*) is flat (≤ flat_tol_abs) and
// inside the bounds (bound_tol_rel).
#include <cstdio>
#include <string>

#include "scp/loop.h"

namespace bdflat::scp::detail {

bool Loop::judge_flat_candidate(
    const Eigen::VectorXd& x, double err_x, double energy_l, double growth, IterationRecord& rec) {
  if (!(err_x <= s.flat_tol_abs)) return false;
  if (rec.energy <= growth * energy_l) {
    e = x;
    err = err_x;
    last_step = rec.kind;
    if (s.record_iterates) sum.iterates.push_back(e);
    return true;
  }
  std::string note = "energy grows " + fmt(rec.energy / energy_l) + "x: rejected";
  if (s.cetm_fallback) {
    keep_fallback(x, rec.energy, rec.iteration, rec.kind);
    note += sum.fallback_iteration == rec.iteration
                ? ", kept as fallback"
                : ", fallback of iteration " + std::to_string(sum.fallback_iteration) +
                      " kept (lower E)";
  }
  rec.notes.push_back(std::move(note));
  return false;
}

bool Loop::keep_fallback(
    const Eigen::VectorXd& x, double energy, int32_t iteration, Finisher from, bool conformal) {
  if (fallback_e.size() > 0 && !(energy < sum.fallback_energy)) return false;
  fallback_e = x;
  fallback_from = from;
  fallback_conformal = conformal;
  sum.fallback_energy = energy;
  sum.fallback_iteration = iteration;
  return true;
}

void Loop::use_fallback_if_not_flat() {
  if (sum.status == Status::kFlat || fallback_e.size() == 0) return;
  const double energy_l = builder.energy(e);
  sum.iterate_energy = energy_l;
  sum.iterate_curvature_error = err;
  const double ratio = sum.fallback_energy / energy_l;
  const bool from_least_change = fallback_from == Finisher::kLeastChange;
  e = fallback_e;
  err = error_of(e);
  sum.status = Status::kFlat;
  sum.finisher = Finisher::kCetmFallback;
  const std::string source =
      fallback_conformal ? "conformal flat metric of e0 (CETM)"
      : from_least_change
          ? "least-change fallback of iteration " + std::to_string(sum.fallback_iteration)
          : "CETM fallback of iteration " + std::to_string(sum.fallback_iteration);
  const std::string what = source + " (flat " + fmt(err) + " rad, E " + fmt(sum.fallback_energy) +
                           " = " + fmt(ratio) + "x the E " + fmt(energy_l) +
                           " of the last SCP iterate at " + fmt(sum.iterate_curvature_error) +
                           " rad)";
  sum.message += "; returned the " + what;
  IterationRecord rec;
  rec.iteration = sum.iterations + 1;
  rec.kind = Finisher::kCetmFallback;
  rec.curvature_error = err;
  rec.energy = sum.fallback_energy;
  rec.step = 1.0;
  rec.notes.push_back(what);
  emit(std::move(rec));
  if (s.record_iterates) sum.iterates.push_back(e);
}

}  // namespace bdflat::scp::detail
