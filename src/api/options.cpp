// bdflat::Options → pipeline::Settings (the mapping `bdflat param` does from its flags, so
// the library and the CLI run the same settings), Options::validate(), the public enum names.
#include <cmath>
#include <cstdio>
#include <string>

#include "api/convert.h"
#include "bdflat/bdflat.h"
#include "pipeline/face_bounds_file.h"

namespace bdflat {
namespace {

variants::Variant internal_variant(Variant v) {
  switch (v) {
    case Variant::kV1:
      return variants::Variant::kV1;
    case Variant::kV2:
      return variants::Variant::kV2;
    case Variant::kV3:
      return variants::Variant::kV3;
    case Variant::kV4:
      return variants::Variant::kV4;
    case Variant::kV5:
      return variants::Variant::kV5;
  }
  return variants::Variant::kV1;
}

}  // namespace

// The names of the internal variants (one table: variants::to_string).
const char* to_string(Variant v) noexcept { return variants::to_string(internal_variant(v)); }

const char* to_string(Outcome s) noexcept {
  switch (s) {
    case Outcome::kFlat:
      return "flat";
    case Outcome::kNotFlat:
      return "not_flat";
    case Outcome::kError:
      return "error";
  }
  return "?";
}

const char* version() noexcept { return BDFLAT_VERSION; }

namespace {

Error bad(const std::string& what) { return make_error(ErrorCode::kInvalidArgument, what); }

// The CLI's rule for a bound (pipeline::squared_bound), the value shown with %g.
Expected<double> squared(double x, pipeline::BoundKind kind, const std::string& name) {
  char shown[32];
  std::snprintf(shown, sizeof shown, "%g", x);
  return pipeline::squared_bound(x, kind, name, shown);
}

bdflat::Status check_bound(const std::optional<double>& x,
                           pipeline::BoundKind kind,
                           const char* name) {
  if (!x) return ok();
  if (auto sq = squared(*x, kind, name); !sq) return sq.error();
  return ok();
}

template <class T>
void take(const std::optional<T>& from, T* to) {
  if (from) *to = *from;
}

void apply_scp(const ScpOptions& o, scp::Settings* s) {
  take(o.subproblem_tol_max, &s->subproblem_tol_max);
  take(o.subproblem_tol_factor, &s->subproblem_tol_factor);
  take(o.subproblem_max_iter, &s->subproblem_max_iter);
  take(o.ipm_warm_start, &s->ipm_warm_start);
  take(o.use_cetm, &s->use_cetm);
  take(o.use_least_change, &s->use_least_change);
  take(o.least_change_max_energy_growth, &s->least_change_max_energy_growth);
  take(o.cetm_threshold, &s->cetm_threshold);
  take(o.cetm_fallback, &s->cetm_fallback);
  take(o.flat_descent, &s->flat_descent);
  take(o.polish, &s->polish);
  take(o.cetm_max_energy_growth, &s->cetm_max_energy_growth);
  take(o.endgame_threshold, &s->endgame_threshold);
  take(o.endgame_stall_steps, &s->endgame_stall_steps);
  take(o.endgame_stall_fraction, &s->endgame_stall_fraction);
  take(o.proximal_weight, &s->builder.proximal_weight);
  take(o.hard_curvature, &s->builder.hard_curvature);
  s->dump_cbf_prefix = o.dump_cbf_prefix;
  s->initial_metric = o.initial_metric;
}

bdflat::Status per_face_bounds(const FaceBoundArrays& pf,
                               int32_t num_faces,
                               std::vector<variants::FaceBounds>* out) {
  const Eigen::VectorXd* arrays[3] = {&pf.max_sigma, &pf.min_sigma, &pf.max_k};
  const char* names[3] = {"per_face.max_sigma", "per_face.min_sigma", "per_face.max_k"};
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    if (arrays[i]->size() == 0) continue;
    any = true;
    if (arrays[i]->size() != num_faces) {
      return bad(std::string(names[i]) + ": " + std::to_string(arrays[i]->size()) + " values for " +
                 std::to_string(num_faces) + " faces");
    }
  }
  if (!any) return ok();
  out->assign(static_cast<size_t>(num_faces), variants::FaceBounds{});
  for (int32_t f = 0; f < num_faces; ++f) {
    variants::FaceBounds& b = (*out)[static_cast<size_t>(f)];
    using pipeline::BoundKind;
    auto value = [&](int i, double* target, BoundKind kind) -> bdflat::Status {
      if (arrays[i]->size() == 0) return ok();
      const double x = (*arrays[i])[f];
      const bool is_max = kind != BoundKind::kMinSigma;
      if (is_max && x == HUGE_VAL) return ok();
      if (!is_max && x == 0.0) return ok();
      const std::string name = std::string(names[i]) + "[" + std::to_string(f) + "]";
      if (!std::isfinite(x)) return bad(name + " = " + std::to_string(x) + " must be finite");
      auto sq = squared(x, kind, name);
      if (!sq) return sq.error();
      *target = *sq;
      return ok();
    };
    if (auto st = value(0, &b.max_sigma_a_sq, BoundKind::kMaxSigma); !st) return st;
    if (auto st = value(1, &b.min_sigma_b_sq, BoundKind::kMinSigma); !st) return st;
    if (auto st = value(2, &b.max_k_sq, BoundKind::kMaxK); !st) return st;
  }
  return ok();
}

}  // namespace

bdflat::Status Options::validate() const {
  using pipeline::BoundKind;
  if (auto st = check_bound(max_sigma, BoundKind::kMaxSigma, "max_sigma"); !st) return st;
  if (auto st = check_bound(min_sigma, BoundKind::kMinSigma, "min_sigma"); !st) return st;
  if (auto st = check_bound(max_k, BoundKind::kMaxK, "max_k"); !st) return st;
  if (threads < 0) return bad("threads must be >= 0");
  if (std::isnan(time_limit_s)) return bad("time_limit_s must be a number");
  if (reference_uv.size() != 0 && reference_uv.cols() != 2) {
    return bad("reference_uv must have 2 columns (got " + std::to_string(reference_uv.cols()) +
               ")");
  }
  if (reference_fuv.size() != 0 && reference_fuv.cols() != 3) {
    return bad("reference_fuv must have 3 columns (got " + std::to_string(reference_fuv.cols()) +
               ")");
  }
  if (auto_cones.enabled) {
    if (auto st = detail::to_placement_settings(auto_cones).validate(); !st) {
      return bad("auto_cones: " + st.error().message);
    }
    if (auto_cones.optimizes_angles() && auto_cones.quantum != 0) {
      return bad(
          "auto_cones: optimize_angles must be false with a quantum (quantized angles stay "
          "placed)");
    }
    if (auto_cones.prune && !auto_cones.optimizes_angles()) {
      return bad("auto_cones: prune needs optimized angles (optimize_angles, no quantum)");
    }
  }
  pipeline::Settings s;
  return detail::to_settings(*this, -1, &s);
}

namespace detail {

cone_placement::Settings to_placement_settings(const AutoConeOptions& a) {
  cone_placement::Settings s;
  s.cone_sigma = a.cone_sigma;
  s.max_cones = a.max_cones;
  s.quantum = a.quantum;
  return s;
}

bdflat::Status to_settings(const Options& o, int32_t num_faces, pipeline::Settings* s) {
  s->scp.builder.variant = internal_variant(o.variant);
  if (o.max_sigma) s->bounds.global.max_sigma_a_sq = *o.max_sigma * *o.max_sigma;
  if (o.min_sigma) s->bounds.global.min_sigma_b_sq = *o.min_sigma * *o.min_sigma;
  if (o.max_k) s->bounds.global.max_k_sq = *o.max_k * *o.max_k;
  s->num_threads = o.threads;
  if (o.max_iterations >= 0) s->scp.max_iterations = o.max_iterations;
  if (o.time_limit_s > 0) s->scp.time_limit_s = o.time_limit_s;
  s->scp.ipm = o.ipm;
  apply_scp(o.scp, &s->scp);
  if (num_faces >= 0) {
    if (auto st = per_face_bounds(o.per_face, num_faces, &s->bounds.per_face); !st) return st;
  }
  if (o.reference_fuv.size() != 0) {
    for (Eigen::Index i = 0; i < o.reference_uv.rows(); ++i) {
      s->reference_uvs.push_back({o.reference_uv(i, 0), o.reference_uv(i, 1)});
    }
    for (Eigen::Index f = 0; f < o.reference_fuv.rows(); ++f) {
      s->reference_face_uvs.push_back(
          {o.reference_fuv(f, 0), o.reference_fuv(f, 1), o.reference_fuv(f, 2)});
    }
  }
  return s->validate();
}

}  // namespace detail
}  // namespace bdflat
