// JSON serialization of the pipeline report (see report_json.h).
#include "pipeline/report_json.h"

#include <cmath>

#include "kernels/memory_info.h"

namespace bdflat::pipeline {
namespace {

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json bound_json(const variants::FaceBounds& b) {
  return {{"max_sigma", b.has_sigma_a() ? num(std::sqrt(b.max_sigma_a_sq)) : nlohmann::json()},
          {"min_sigma", b.has_sigma_b() ? num(std::sqrt(b.min_sigma_b_sq)) : nlohmann::json()},
          {"max_k", b.has_k() ? num(std::sqrt(b.max_k_sq)) : nlohmann::json()}};
}

nlohmann::json solver_events_json(const scp::SolverEvents& e) {
  return {{"factor_retries", e.factor_retries},
          {"best_iterate_returns", e.best_iterate_returns},
          {"exact_resolves", e.exact_resolves},
          {"kkt_path_switches", e.kkt_path_switches},
          {"unusable_subproblems", e.unusable_subproblems}};
}

nlohmann::json stat_json(const Stat& s) { return {{"max", num(s.max)}, {"mean", num(s.mean)}}; }

// The answer of a run in one block; the same values appear at their detailed key paths.
nlohmann::json summary_json(const Report& r) {
  return {{"status", to_string(r.status)},
          {"stop_reason", scp::to_string(r.scp.reason)},
          {"finisher", scp::to_string(r.scp.finisher)},
          {"curvature_error_deg", num(r.scp.final_curvature_error * 180.0 / std::acos(-1.0))},
          {"max_sqrt_tau", num(r.distortion.sqrt_tau.max)},
          {"mean_sqrt_tau", num(r.distortion.sqrt_tau.mean)},
          {"max_k", num(r.distortion.k.max)},
          {"mean_k", num(r.distortion.k.mean)},
          {"flips", r.flips},
          {"scp_iterations", r.scp.iterations},
          {"ipm_iterations", r.scp.ipm_iterations},
          {"seconds", r.timings.total_s},
          {"message", r.message}};
}

// Peak resident (VmHWM) and virtual (VmPeak) memory of the process so far and its
// address-space limit, in MiB; null where unknown / unlimited.
nlohmann::json memory_json() {
  auto mib = [](int64_t bytes) {
    return bytes < 0 ? nlohmann::json() : nlohmann::json(static_cast<double>(bytes) / 1048576.0);
  };
  return {{"peak_rss_mib", mib(kernels::peak_resident_bytes())},
          {"peak_virtual_mib", mib(kernels::peak_virtual_bytes())},
          {"address_space_limit_mib", mib(kernels::address_space_limit_bytes())}};
}

nlohmann::json input_json(const RunInputs& in) {
  nlohmann::json j = {{"mesh", in.mesh_path}, {"cones", in.cones_path}};
  if (!in.cones_path.empty()) {
    j["cones_convention"] = in.cones_convention;
    j["cone_warnings"] = in.cone_warnings;
  }
  return j;
}

}  // namespace

nlohmann::json settings_json(const Settings& s) {
  const scp::Settings& c = s.scp;
  return {
      {"variant", variants::to_string(c.builder.variant)},
      {"curvature_term", c.builder.hard_curvature ? "hard" : "soft_inf_norm"},
      {"lambda_factor", c.builder.lambda_factor},
      {"energy_floor", c.builder.energy_floor},
      {"proximal_weight", c.builder.proximal_weight},
      {"total_curvature_factor", c.builder.total_curvature_factor},
      {"max_iterations", c.max_iterations},
      {"time_limit_s", num(c.time_limit_s)},
      {"flat_tol_abs", c.flat_tol_abs},
      {"max_halvings", c.max_halvings},
      {"use_cetm", c.use_cetm},
      {"use_least_change", c.use_least_change},
      {"least_change_max_energy_growth", c.least_change_max_energy_growth},
      {"cetm_threshold", c.cetm_threshold},
      {"cetm_threshold_rel", c.cetm_threshold_rel},
      {"subproblem_tol_max", c.subproblem_tol_max},
      {"subproblem_tol_factor", c.subproblem_tol_factor},
      {"subproblem_max_iter", c.subproblem_max_iter},
      {"ipm_warm_start", c.ipm_warm_start},
      {"cetm_retry_factor", c.cetm_retry_factor},
      {"cetm_stall_step", c.cetm_stall_step},
      {"cetm_max_energy_growth", c.cetm_max_energy_growth},
      {"bound_tol_rel", c.bound_tol_rel},
      {"kkt_fallback", c.kkt_fallback},
      {"warm_start", c.initial_metric.size() > 0},
      {"endgame_threshold", c.endgame_threshold},
      {"endgame_stall_steps", c.endgame_stall_steps},
      {"endgame_stall_fraction", c.endgame_stall_fraction},
      {"cetm_fallback", c.cetm_fallback},
      {"flat_descent", c.flat_descent},
      {"polish", c.polish},
      {"layout_tol_length_rel", s.layout.tol_length_rel},
      {"variant_default_bounds", bound_json(variants::default_bounds(c.builder.variant))},
      {"user_bounds", bound_json(s.bounds.global)},
      {"per_face_bounds", !s.bounds.per_face.empty()},
      {"threads", s.num_threads},
      {"ipm",
       {{"max_iter", c.ipm.max_iter},
        {"tol_gap_rel", c.ipm.tol_gap_rel},
        {"tol_feas", c.ipm.tol_feas}}},
      {"cetm",
       {{"max_iterations", c.cetm.max_iterations},
        {"tol_angle_abs", c.cetm.tol_angle_abs},
        {"tol_angle_floor", c.cetm.tol_angle_floor}}},
  };
}

nlohmann::json report_json(const Report& r) {
  nlohmann::json it = nlohmann::json::array();
  for (const scp::IterationRecord& h : r.scp.history) {
    it.push_back({{"iteration", h.iteration},
                  {"kind", scp::to_string(h.kind)},
                  {"stalled", h.stalled},
                  {"curvature_error", num(h.curvature_error)},
                  {"energy", num(h.energy)},
                  {"lambda", num(h.lambda)},
                  {"step", h.step},
                  {"halvings", h.halvings},
                  {"ipm_iterations", h.ipm_iterations},
                  {"ipm_tol", h.ipm_tol},
                  {"pulled_to_bounds", h.pulled_to_bounds},
                  {"model_error", num(h.model_error)},
                  {"ipm_status", h.status_text()},
                  {"seconds", h.seconds}});
  }
  const layout::LayoutReport& lr = r.layout.report;
  nlohmann::json j = {
      {"summary", summary_json(r)},
      {"status", to_string(r.status)},
      {"message", r.message},
      {"settings", settings_json(r.settings)},
      {"iterations", it},
      {"scp",
       {{"iterations", r.scp.iterations},
        {"status", scp::to_string(r.scp.status)},
        {"stop_reason", scp::to_string(r.scp.reason)},
        {"message", r.scp.message},
        {"initial_curvature_error", num(r.scp.initial_curvature_error)},
        {"start_scale", r.scp.start_scale},
        {"final_curvature_error", num(r.scp.final_curvature_error)},
        {"initial_energy", num(r.scp.initial_energy)},
        {"final_energy", num(r.scp.final_energy)},
        {"cetm_accepted", r.scp.cetm_accepted},
        {"cetm_attempts", r.scp.cetm_attempts},
        {"least_change_attempts", r.scp.least_change_attempts},
        {"flat_descent_steps", r.scp.flat_descent_steps},
        {"floor_polish_steps", r.scp.floor_polish_steps},
        {"finisher", scp::to_string(r.scp.finisher)},
        {"endgame_stalls", r.scp.endgame_stalls},
        {"ipm_analyses", r.scp.ipm_analyses},
        {"ipm_iterations", r.scp.ipm_iterations},
        {"solver_events", solver_events_json(r.scp.events)}}},
      {"distortion",
       {{"sqrt_tau", stat_json(r.distortion.sqrt_tau)},
        {"sigma_a", stat_json(r.distortion.sigma_a)},
        {"inv_sigma_b", stat_json(r.distortion.inv_sigma_b)},
        {"k", stat_json(r.distortion.k)}}},
      {"flips", r.flips},
      {"worst_angle_error", num(r.worst_angle_error)},
      {"constrained_vertices", r.num_constrained},
      {"cones", r.num_cones},
      {"layout",
       {{"status", layout::to_string(lr.status)},
        {"method", to_string(r.layout_method)},
        {"message", lr.message},
        {"max_length_error_rel", num(lr.max_length_error_rel)},
        {"max_seam_mismatch_rel", num(lr.max_seam_mismatch_rel)},
        {"max_angle_sum_error", num(lr.max_angle_sum_error)},
        {"cut_edges", r.cut.num_cut_edges},
        {"cut_vertices", r.cut.cut_mesh.num_cut_vertices}}},
      {"timings",
       {{"scp_s", r.timings.scp_s},
        {"cetm_s", r.timings.cetm_s},
        {"ipm_s", r.scp.ipm_seconds},
        {"cut_s", r.timings.cut_s},
        {"layout_s", r.timings.layout_s},
        {"stats_s", r.timings.stats_s},
        {"total_s", r.timings.total_s}}},
      {"memory", memory_json()},
      {"threads_used", r.threads_used},
  };
  if (r.tightest_bound.computed || !r.tightest_bound.message.empty()) {
    const TightestBound& t = r.tightest_bound;
    j["tightest_bound"] = {{"computed", t.computed},
                           {"v1_status", scp::to_string(t.v1_status)},
                           {"max_sqrt_tau", num(t.max_sqrt_tau)},
                           {"max_sigma", num(t.max_sqrt_tau)},
                           {"min_sigma", num(1.0 / t.max_sqrt_tau)},
                           {"max_conformal_distortion", num(t.max_conformal)},
                           {"scp_iterations", t.scp_iterations},
                           {"seconds", t.seconds},
                           {"message", t.message}};
  }
  if (r.scp.fallback_iteration >= 0) {  // a flat CETM metric was kept as the fallback
    j["scp"]["cetm_fallback"] = {
        {"kept", true},
        {"used", r.scp.finisher == scp::Finisher::kCetmFallback},
        {"iteration", r.scp.fallback_iteration},
        {"energy", num(r.scp.fallback_energy)},
        {"iterate_energy", num(r.scp.iterate_energy)},
        {"iterate_curvature_error", num(r.scp.iterate_curvature_error)},
        {"energy_ratio", num(r.scp.fallback_energy / r.scp.iterate_energy)}};
  }
  return j;
}

nlohmann::json report_json(const Report& r, const mesh::Topology& topo, const RunInputs& inputs) {
  const std::vector<double>& theta_hat = r.final_targets;
  nlohmann::json j = report_json(r);
  j["input"] = input_json(inputs);
  j["input"].update({{"vertices", topo.num_vertices},
                     {"faces", topo.num_faces},
                     {"edges", topo.num_edges},
                     {"components", topo.num_components},
                     {"genus", topo.genus()},
                     {"boundary_loops", topo.boundary_loops.size()},
                     {"min_corner_angle_deg", r.min_input_angle * 180.0 / std::acos(-1.0)},
                     {"min_corner_angle_face", r.min_input_angle_face}});
  j["output"] = inputs.output;
  nlohmann::json targets = nlohmann::json::array();
  const double two_pi = 2 * std::acos(-1.0);
  for (size_t v = 0; v < theta_hat.size(); ++v) {
    const double t = theta_hat[v];
    if (!std::isnan(t) && std::abs(t - two_pi) > 1e-12)
      targets.push_back({{"vertex", v}, {"angle", t}});
  }
  j["targets"] = std::move(targets);
  return j;
}

nlohmann::json error_report_json(const std::string& message,
                                 const Settings& settings,
                                 const RunInputs& inputs) {
  return {{"summary", {{"status", "error"}, {"message", message}}},
          {"status", "error"},
          {"message", message},
          {"settings", settings_json(settings)},
          {"input", input_json(inputs)},
          {"memory", memory_json()},
          {"output", inputs.output}};
}

}  // namespace bdflat::pipeline
