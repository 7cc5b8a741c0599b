// parametrize(): stage orchestration (see pipeline.h). Each stage is one call into its
// module; this file only wires inputs to outputs, times the stages and decides the status.
#include "pipeline/pipeline.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "curvature/curvature.h"
#include "kernels/parallel_for.h"
#include "kernels/thread_pool.h"
#include "kernels/timer.h"
#include "variants/problem_builder.h"

namespace bdflat::pipeline {

const char* to_string(LayoutMethod m) noexcept {
  switch (m) {
    case LayoutMethod::kDevelop:
      return "develop";
    case LayoutMethod::kLscm:
      return "lscm";
  }
  return "unknown";
}

bdflat::Status Settings::validate() const {
  if (num_threads < 0) return make_error(ErrorCode::kInvalidArgument, "num_threads must be >= 0");
  if (auto st = scp.validate(); !st) return st;
  if (auto st = cut.validate(); !st) return st;
  if (auto st = layout.validate(); !st) return st;
  if (auto st = bounds.global.validate(); !st) {
    return make_error(ErrorCode::kInvalidArgument, "bounds: " + st.error().message);
  }
  return ok();
}

namespace {

// V_c and K0 from the per-vertex targets: K0 = flat − Θ (2π − Θ interior, π − Θ boundary).
void curvature_targets(const mesh::Topology& topo,
                       const std::vector<double>& theta,
                       variants::BuilderInput* in,
                       int32_t* num_cones) {
  const Eigen::VectorXd flat = curvature::flat_angle_sums(topo);
  in->target_curvature = Eigen::VectorXd::Zero(topo.num_vertices);
  in->constrained.assign(static_cast<size_t>(topo.num_vertices), 0);
  *num_cones = 0;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto vs = static_cast<size_t>(v);
    if (std::isnan(theta[vs]) || !topo.vertex_referenced[vs]) continue;
    in->constrained[vs] = 1;
    in->target_curvature[v] = flat[v] - theta[vs];
    if (std::abs(in->target_curvature[v]) > 1e-9) ++*num_cones;
  }
}

// Report::final_targets: a free interior vertex (no curvature row: its angle was optimized
// with the rest of the metric) takes the angle sum of the final metric e, and becomes a cone
// of the cut unless that angle is within 1e-9 of 2π (then its target is 2π, as the layout
// checks measure it). Free cone angles are our extension, not [CLW16]'s (its cones are
// prescribed, §7): the SCP simply has no curvature row there, which only enlarges the
// feasible set of each subproblem.
void free_cone_angles(const mesh::Topology& topo,
                      const std::vector<double>& theta,
                      const Eigen::VectorXd& e,
                      Report* r,
                      std::vector<uint8_t>* is_cone) {
  r->final_targets = theta;
  r->num_free_cones = 0;
  Eigen::VectorXd sums;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto vs = static_cast<size_t>(v);
    if (!std::isnan(theta[vs]) || topo.vertex_on_boundary[vs] != 0 || !topo.vertex_referenced[vs])
      continue;
    if (sums.size() == 0) sums = curvature::angle_sums(topo, e);
    const bool flat = std::abs(sums[v] - 2.0 * std::numbers::pi) <= 1e-9;
    r->final_targets[vs] = flat ? 2.0 * std::numbers::pi : sums[v];
    (*is_cone)[vs] = flat ? uint8_t{0} : layout::full_turn_flag(sums[v]);
    r->num_free_cones += (*is_cone)[vs] != 0 ? 1 : 0;
  }
  r->num_cones += r->num_free_cones;
}

bdflat::Status reference_input(const mesh::Mesh& mesh,
                               const mesh::Topology& topo,
                               const Settings& s,
                               variants::BuilderInput* in) {
  if (s.scp.builder.variant != variants::Variant::kV5) return ok();
  const bool own = !s.reference_uvs.empty();
  const auto& uvs = own ? s.reference_uvs : mesh.uvs;
  const auto& fuv = own ? s.reference_face_uvs : mesh.face_uvs;
  if (uvs.empty() || fuv.size() != static_cast<size_t>(topo.num_faces)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "variant v5 needs a reference map: UVs for every face (input `vt` or "
                      "--reference)");
  }
  auto ref = reference_coords(topo, in->e0, uvs, fuv);
  if (!ref) return ref.error();
  in->reference = std::move(*ref);
  return ok();
}

// Below this smallest input corner angle (0.1°) a failed or not flat run names the sliver:
// the linearized curvature holds only for tiny steps there (bench/RESULTS.md: twirl, helmet
// and focal-octa, whose corners go down to 0.008°, 3e-4°).
constexpr double kSliverAngle = 0.1 * std::numbers::pi / 180.0;

std::string sliver_note(const Report& r) {
  if (!(r.min_input_angle < kSliverAngle) || r.min_input_angle_face < 0) return "";
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "; the mesh has nearly degenerate triangles (smallest corner angle %.3g deg, face "
                "%d), which can keep the metric from becoming flat: repair or remesh them",
                r.min_input_angle * 180.0 / std::numbers::pi, r.min_input_angle_face);
  return buf;
}

void decide_status(Report* r) {
  const layout::LayoutReport& lr = r->layout.report;
  if (r->scp.status == scp::Status::kError) {
    r->status = Status::kError;
    r->message = "SCP failed: " + r->scp.message + sliver_note(*r);
  } else if (r->scp.status == scp::Status::kNotFlat) {
    r->status = Status::kNotFlat;
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.3g", r->worst_angle_error * 180.0 / std::numbers::pi);
    r->message = r->scp.message + "; curvature error " + buf + " deg; layout: " + lr.message;
    if (!r->tightest_bound.message.empty()) r->message += "; " + r->tightest_bound.message;
    r->message += sliver_note(*r);
  } else if (lr.status != layout::LayoutStatus::kValid || r->flips > 0) {
    r->status = Status::kError;
    r->message = std::string("flat metric but the layout check failed: ") +
                 layout::to_string(lr.status) + ": " + lr.message;
  } else {
    r->status = Status::kFlat;
    r->message = r->scp.message + "; " + std::to_string(r->scp.iterations) + " SCP iterations" +
                 (r->scp.cetm_accepted ? " + CETM" : "") + " (finisher " +
                 scp::to_string(r->scp.finisher) + ")";
  }
}

}  // namespace

Expected<Report> parametrize(const mesh::Mesh& mesh,
                             const mesh::Topology& topo,
                             const std::vector<double>& theta_hat,
                             const Settings& settings,
                             const scp::ProgressCallback& progress) {
  kernels::Timer total;
  if (auto st = settings.validate(); !st) return st.error();
  if (theta_hat.size() != static_cast<size_t>(topo.num_vertices)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "targets: " + std::to_string(theta_hat.size()) + " values for " +
                          std::to_string(topo.num_vertices) + " vertices");
  }
  kernels::ScopedNumThreads threads(settings.num_threads);
  Report r;
  r.threads_used = kernels::max_threads();  // 1 under an address-space limit (blas_buffers.h)
  r.settings = settings;
  r.settings.scp.ipm.num_threads = settings.num_threads;
  variants::BuilderInput in;
  in.topology = &topo;
  auto e0 = curvature::input_metric(topo, mesh.positions);
  if (!e0) return e0.error();
  in.e0 = std::move(*e0);
  const curvature::SmallestCorner corner = curvature::smallest_corner(topo, in.e0);
  r.min_input_angle = corner.angle;
  r.min_input_angle_face = corner.face;
  curvature_targets(topo, theta_hat, &in, &r.num_cones);
  r.num_constrained = 0;
  for (uint8_t c : in.constrained) r.num_constrained += c;
  auto bounds =
      variants::effective_bounds(settings.scp.builder.variant, settings.bounds, topo.num_faces);
  if (!bounds) return bounds.error();
  in.bounds = std::move(*bounds);
  if (auto st = reference_input(mesh, topo, settings, &in); !st) return st.error();
  const Eigen::VectorXd e_input = in.e0;
  std::vector<uint8_t> is_cone(static_cast<size_t>(topo.num_vertices), 0);
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto vs = static_cast<size_t>(v);
    is_cone[vs] = in.constrained[vs] && std::abs(in.target_curvature[v]) > 1e-9;
    if (is_cone[vs] != 0 && topo.vertex_on_boundary[vs] == 0) {  // θ̂ = 2π − K0
      is_cone[vs] = layout::full_turn_flag(2.0 * std::numbers::pi - in.target_curvature[v]);
    }
  }
  {  // Stage 1: SCP + CETM; if the bounds stopped it, the V1 run naming the tightest bound.
    kernels::ScopedTimer t(&r.timings.scp_s);
    variants::BuilderInput in_v1;  // a copy of the input only if it may be needed
    if (settings.suggest_tightest_bound) in_v1 = in;
    auto sum = scp::minimize(std::move(in), r.settings.scp, progress);
    if (!sum) return sum.error();
    r.scp = std::move(*sum);
    if (wants_tightest_bound(settings, in_v1.bounds, r.scp)) {
      r.tightest_bound = tightest_bound(progress, std::move(in_v1), r.settings,
                                        settings.scp.time_limit_s - total.seconds());
    }
  }
  r.timings.cetm_s = r.scp.cetm_seconds;
  r.worst_angle_error = r.scp.final_curvature_error;
  free_cone_angles(topo, theta_hat, r.scp.e, &r, &is_cone);
  {  // Stage 2: cut graph through the cones.
    kernels::ScopedTimer t(&r.timings.cut_s);
    auto cut = layout::compute_cut_graph(topo, is_cone, settings.cut);
    if (!cut) return cut.error();
    r.cut = std::move(*cut);
  }
  {  // Stage 3: layout from the final squared lengths, with its checks. A flat metric is
     // developed exactly; one that is not flat keeps a usable map [CLW16 §9.2] by a
     // least-squares conformal layout of its faces (the development would pile its curvature
     // into flips and huge length errors).
    kernels::ScopedTimer t(&r.timings.layout_s);
    const std::vector<double> ell(r.scp.e.data(), r.scp.e.data() + r.scp.e.size());
    r.layout_method =
        r.scp.status == scp::Status::kNotFlat ? LayoutMethod::kLscm : LayoutMethod::kDevelop;
    auto lay = r.layout_method == LayoutMethod::kLscm
                   ? layout::lscm_layout_from_lengths(topo, r.cut.cut_mesh, ell, settings.layout)
                   : layout::layout_from_lengths(topo, r.cut.cut_mesh, ell, settings.layout);
    if (!lay) return lay.error();
    r.layout = std::move(*lay);
    r.flips = r.layout.report.num_flipped + r.layout.report.num_degenerate;
  }
  {  // Stage 4: distortion statistics of the final metric.
    kernels::ScopedTimer t(&r.timings.stats_s);
    r.distortion = distortion_stats(topo, e_input, r.scp.e);
  }
  decide_status(&r);
  r.timings.total_s = total.seconds();
  return r;
}

}  // namespace bdflat::pipeline
