// auto_cones_options.h: option parsing and the placement step with its report object.
#include "auto_cones_options.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "curvature/curvature.h"

namespace bdflat::cli {

const char* const kAutoConeUsage =
    "  --auto-cones          place cones automatically (added to --cones if given): greedy on\n"
    "                        the conformal scale factor u (Poisson solve, cone where |u| is\n"
    "                        largest) until e^((max u - min u)/2) <= --cone-sigma\n"
    "  --cone-sigma X        target scale distortion of the conformal map with the cones (> 1,\n"
    "                        default 2); the V1 result's max sqrt(tau) is at most about this\n"
    "  --max-cones N         at most N placed cones (default 64)\n"
    "  --cone-quantum Q      cone angles multiples of Q (radians or pi/k, e.g. pi/2),\n"
    "                        Gauss-Bonnet kept exact\n";

const char* const kConeAngleUsage =
    "  --cone-angles A       optimized (default): the placed cones' angles are free, chosen\n"
    "                        by the variant's optimization with the metric (the report's\n"
    "                        targets give them); placed: fixed at the placement's angles\n"
    "                        (always so with --cone-quantum)\n";

void add_auto_cone_options(ArgSpec* spec) {
  spec->flags.insert("--auto-cones");
  spec->options.insert({"--cone-sigma", "--max-cones", "--cone-quantum"});
}

void add_cone_angle_option(ArgSpec* spec) { spec->options.insert("--cone-angles"); }

std::optional<double> parse_angle(const std::string& text) {
  const double pi = std::acos(-1.0);
  auto number = [](const std::string& s, double* x) {
    if (s.empty()) return false;
    char* end = nullptr;
    *x = std::strtod(s.c_str(), &end);
    return *end == '\0' && std::isfinite(*x);
  };
  const size_t p = text.find("pi");
  double x = 0;
  if (p == std::string::npos) return number(text, &x) ? std::optional<double>(x) : std::nullopt;
  std::string head = text.substr(0, p), tail = text.substr(p + 2);
  if (!head.empty() && head.back() == '*') head.pop_back();
  double a = 1, b = 1;
  if (!head.empty() && !number(head, &a)) return std::nullopt;
  if (!tail.empty() && (tail[0] != '/' || !number(tail.substr(1), &b) || b == 0)) {
    return std::nullopt;
  }
  return a * pi / b;
}

std::string read_auto_cone_options(const Args& args, AutoConeOptions* out) {
  std::string err;
  out->enabled = args.has("--auto-cones");
  if (auto x = args.get_double("--cone-sigma", &err)) out->settings.cone_sigma = *x;
  if (auto n = args.get_int("--max-cones", &err)) {
    if (*n < 0 || *n > std::numeric_limits<int32_t>::max()) return "--max-cones must be >= 0";
    out->settings.max_cones = static_cast<int32_t>(*n);
  }
  if (!err.empty()) return err;
  if (auto q = args.get("--cone-quantum")) {
    auto x = parse_angle(*q);
    if (!x) return "--cone-quantum: '" + *q + "' is not an angle (radians or e.g. pi/2)";
    out->settings.quantum = *x;
  }
  if (auto a = args.get("--cone-angles")) {
    if (*a != "optimized" && *a != "placed") {
      return "--cone-angles must be optimized or placed (got '" + *a + "')";
    }
    out->optimize_angles = *a == "optimized";
    if (out->optimize_angles && out->settings.quantum != 0) {
      return "--cone-angles optimized cannot keep --cone-quantum angles (they stay placed)";
    }
  } else if (out->settings.quantum != 0) {
    out->optimize_angles = false;
  }
  if (auto v = out->settings.validate(); !v) {
    return "cone placement: " + v.error().message + " (--cone-sigma, --max-cones, --cone-quantum)";
  }
  return "";
}

Expected<AutoConeOutcome> place_auto_cones(const mesh::Mesh& mesh,
                                           const mesh::Topology& topo,
                                           const std::vector<double>& given_theta,
                                           const cone_placement::Settings& settings) {
  auto e0 = curvature::squared_lengths_from_positions(topo, mesh.positions);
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
      {"angles", "placed"},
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
  return out;
}

void free_placed_cone_angles(const AutoConeOptions& opt,
                             const nlohmann::json& report,
                             std::vector<double>* theta) {
  if (!opt.optimize_angles) return;
  for (const nlohmann::json& c : report.at("cones")) {
    (*theta)[c.at(0).get<size_t>()] = std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace bdflat::cli
