// auto_cones.h: the placement step and its report object.
#include "pipeline/auto_cones.h"

#include <cmath>
#include <limits>

#include "curvature/curvature.h"

namespace bdflat::pipeline {

Expected<AutoConeOutcome> place_auto_cones(const mesh::Mesh& mesh,
                                           const mesh::Topology& topo,
                                           const std::vector<double>& given_theta,
                                           const cone_placement::Settings& settings,
                                           bool optimize_angles) {
  auto e0 = curvature::input_metric(topo, mesh.positions);
  if (!e0) return e0.error();
  auto r = cone_placement::place_cones(topo, *e0, given_theta, settings);
  if (!r) return r.error();
  nlohmann::json cones = nlohmann::json::array();
  for (const cone_placement::Cone& c : r->cones) cones.push_back({c.vertex, c.angle});
  nlohmann::json history = nlohmann::json::array();
  for (const cone_placement::HistoryEntry& h : r->history) {
    history.push_back({{"cones", h.num_cones}, {"log_range", h.log_range}});
  }
  AutoConeOutcome out;
  out.report = {
      {"method", "greedy conformal scale factor"},
      {"settings",
       {{"cone_sigma", settings.cone_sigma},
        {"max_cones", settings.max_cones},
        {"quantum", settings.quantum}}},
      {"num_cones", r->cones.size()},
      {"angles", optimize_angles ? "optimized" : "placed"},
      {"cones", std::move(cones)},
      {"stop_reason", cone_placement::to_string(r->stop)},
      {"message", r->message},
      {"target_log_range", r->target_log_range},
      {"log_range", r->log_range},
      {"final_log_range", r->final_log_range},
      {"conformal_sigma_estimate", std::exp(0.5 * r->final_log_range)},
      {"gauss_bonnet_residual", r->gauss_bonnet_residual},
      {"factorizations", r->num_factorizations},
      {"history", std::move(history)},
      {"seconds", r->seconds},
  };
  out.theta_hat = std::move(r->theta_hat);
  out.cones = std::move(r->cones);
  if (optimize_angles) {
    for (const cone_placement::Cone& c : out.cones) {
      out.theta_hat[static_cast<size_t>(c.vertex)] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  return out;
}

nlohmann::json cone_report_with_final_angles(const AutoConeOutcome& placed,
                                             const std::vector<double>& final_targets) {
  nlohmann::json final_angles = nlohmann::json::array();
  for (const cone_placement::Cone& c : placed.cones) {
    final_angles.push_back({c.vertex, final_targets[static_cast<size_t>(c.vertex)]});
  }
  nlohmann::json j = placed.report;
  j["final_angles"] = std::move(final_angles);
  return j;
}

}  // namespace bdflat::pipeline
