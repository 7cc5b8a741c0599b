// ipm::Settings::validate: the first field out of range, by name.
#include "ipm/settings.h"

#include <cmath>
#include <string>

namespace bdflat::ipm {
namespace {

::bdflat::Status bad(const char* field, const char* why) {
  return make_error(ErrorCode::kInvalidArgument, std::string("ipm::Settings.") + field + " " + why);
}

}  // namespace

const char* to_string(KktMethod m) noexcept {
  switch (m) {
    case KktMethod::kAuto:
      return "auto";
    case KktMethod::kNormalCholmod:
      return "cholmod";
    case KktMethod::kQuasidefiniteMumps:
      return "mumps";
    case KktMethod::kQuasidefiniteSupernodal:
      return "ldl";
  }
  return "?";
}

const char* to_string(StartPoint p) noexcept {
  switch (p) {
    case StartPoint::kBalanced:
      return "balanced";
    case StartPoint::kUnitShift:
      return "unit_shift";
  }
  return "?";
}

::bdflat::Expected<KktMethod> parse_kkt_method(std::string_view name) {
  for (KktMethod m : {KktMethod::kAuto, KktMethod::kNormalCholmod, KktMethod::kQuasidefiniteMumps,
                      KktMethod::kQuasidefiniteSupernodal}) {
    if (name == to_string(m)) return m;
  }
  if (name == "normal") return KktMethod::kNormalCholmod;
  if (name == "quasidefinite") return KktMethod::kQuasidefiniteMumps;
  return make_error(ErrorCode::kInvalidArgument, "unknown KKT method '" + std::string(name) +
                                                     "' (expected auto, cholmod, mumps or ldl)");
}

::bdflat::Status Settings::validate() const {
  const struct {
    const char* name;
    double v;
  } positive[] = {{"tol_gap_abs", tol_gap_abs},
                  {"tol_gap_rel", tol_gap_rel},
                  {"tol_feas", tol_feas},
                  {"tol_infeas_abs", tol_infeas_abs},
                  {"tol_infeas_rel", tol_infeas_rel},
                  {"tol_ktratio", tol_ktratio},
                  {"reduced_tol_gap_abs", reduced_tol_gap_abs},
                  {"reduced_tol_gap_rel", reduced_tol_gap_rel},
                  {"reduced_tol_feas", reduced_tol_feas},
                  {"reduced_tol_infeas_abs", reduced_tol_infeas_abs},
                  {"reduced_tol_infeas_rel", reduced_tol_infeas_rel},
                  {"reduced_tol_ktratio", reduced_tol_ktratio},
                  {"time_limit_s", time_limit_s},
                  {"dynamic_shift_initial", dynamic_shift_initial},
                  {"equilibrate_min", equilibrate_min},
                  {"equilibrate_max", equilibrate_max}};
  for (const auto& f : positive) {
    if (!(f.v > 0.0) || std::isnan(f.v)) return bad(f.name, "must be > 0");
  }
  if (!(max_step_fraction > 0.0 && max_step_fraction < 1.0))
    return bad("max_step_fraction", "must be in (0, 1)");
  if (!(min_step >= 0.0 && min_step < 1.0)) return bad("min_step", "must be in [0, 1)");
  if (max_correctors < 0) return bad("max_correctors", "must be >= 0");
  if (!(corrector_step_increase > 0.0 && corrector_step_increase <= 1.0)) {
    return bad("corrector_step_increase", "must be in (0, 1]");
  }
  if (!(corrector_beta_min > 0.0 && corrector_beta_min < 1.0 && corrector_beta_max > 1.0) ||
      !std::isfinite(corrector_beta_max)) {
    return bad("corrector_beta_min/corrector_beta_max", "must satisfy 0 < min < 1 < max < inf");
  }
  if (!(corrector_min_gain >= 1.0) || !std::isfinite(corrector_min_gain)) {
    return bad("corrector_min_gain", "must be finite and >= 1");
  }
  if (!(static_reg >= 0.0) || !std::isfinite(static_reg))
    return bad("static_reg", "must be finite and >= 0");
  if (!(static_reg_proportional >= 0.0 && static_reg_proportional < 1.0)) {
    return bad("static_reg_proportional", "must be in [0, 1)");
  }
  if (!(dynamic_shift_growth > 1.0)) return bad("dynamic_shift_growth", "must be > 1");
  if (!(refine_reltol >= 0.0) || !(refine_abstol >= 0.0))
    return bad("refine_reltol/refine_abstol", "must be >= 0");
  if (!(refine_stop_ratio >= 1.0)) return bad("refine_stop_ratio", "must be >= 1");
  if (!(refine_tol_factor >= 0.0) || !std::isfinite(refine_tol_factor))
    return bad("refine_tol_factor", "must be >= 0 and finite");
  if (max_iter < 1) return bad("max_iter", "must be >= 1");
  if (max_factor_retries < 0) return bad("max_factor_retries", "must be >= 0");
  if (refine_max_iter < 0) return bad("refine_max_iter", "must be >= 0");
  if (num_threads < 0) return bad("num_threads", "must be >= 0");
  if (dense_column_min_nnz < 1) return bad("dense_column_min_nnz", "must be >= 1");
  if (!(dense_column_factor > 0.0)) return bad("dense_column_factor", "must be > 0");
  if (max_dense_columns < 0) return bad("max_dense_columns", "must be >= 0");
  if (!(max_dense_border_mib > 0.0)) return bad("max_dense_border_mib", "must be > 0");
  if (unreduced_row_min_nnz < 1) return bad("unreduced_row_min_nnz", "must be >= 1");
  if (quasidefinite_min_size < 0) return bad("quasidefinite_min_size", "must be >= 0");
  if (equilibrate_passes < 0) return bad("equilibrate_passes", "must be >= 0");
  if (!(equilibrate_min <= 1.0 && equilibrate_max >= 1.0)) {
    return bad("equilibrate_min/equilibrate_max", "must satisfy min <= 1 <= max");
  }
  return ::bdflat::ok();
}

}  // namespace bdflat::ipm
