// cone_pruning.h: candidates, rounds, the choice of the kept cones, the report.
#include "pipeline/cone_pruning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "curvature/curvature.h"
#include "kernels/timer.h"

namespace bdflat::pipeline {

std::vector<mesh::Index> keep_least_flat(const mesh::Topology& topo,
                                         const std::vector<mesh::Index>& candidates,
                                         const std::vector<double>& final_targets,
                                         size_t keep) {
  const Eigen::VectorXd flat = curvature::flat_angle_sums(topo);
  const std::vector<mesh::Index> comp = mesh::vertex_components(topo);
  std::vector<double> away(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    const mesh::Index v = candidates[i];
    const double d = std::fabs(final_targets[static_cast<size_t>(v)] - flat[v]);
    away[i] = std::isfinite(d) ? d : 0.0;
  }
  std::vector<size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return away[a] > away[b]; });
  std::vector<uint8_t> take(candidates.size(), 0);
  std::vector<uint8_t> has(static_cast<size_t>(topo.num_components), 0);
  size_t taken = 0;
  for (size_t i : order) {  // the least flat cone of every component first (Gauss-Bonnet)
    const mesh::Index c = comp[static_cast<size_t>(candidates[i])];
    if (c == mesh::kInvalid || has[static_cast<size_t>(c)] != 0) continue;
    has[static_cast<size_t>(c)] = 1;
    take[i] = 1;
    ++taken;
  }
  for (size_t i : order) {
    if (taken >= keep) break;
    if (take[i] == 0) {
      take[i] = 1;
      ++taken;
    }
  }
  std::vector<mesh::Index> kept;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (take[i] != 0) kept.push_back(candidates[i]);
  }
  return kept;
}

void use_pruned_start(const PrunedCones& pruned, Settings* settings) {
  if (pruned.initial_metric.size() != 0) settings->scp.initial_metric = pruned.initial_metric;
  settings->scp.time_limit_s = std::max(1e-3, settings->scp.time_limit_s - pruned.seconds);
}

namespace {

// The outcome with only `kept` of the candidates' cones: the others back to their given
// targets (a candidate is an interior vertex the given targets leave flat).
// The report is the plain placement's (why it chose N cones), with the kept cones.
AutoConeOutcome restrict_to(const AutoConeOutcome& candidates,
                            const nlohmann::json& report,
                            const std::vector<double>& given_theta,
                            const std::vector<mesh::Index>& kept) {
  AutoConeOutcome out = candidates;
  out.report = report;
  std::vector<uint8_t> keep(given_theta.size(), 0);
  for (mesh::Index v : kept) keep[static_cast<size_t>(v)] = 1;
  out.cones.clear();
  nlohmann::json cones = nlohmann::json::array();
  for (const cone_placement::Cone& c : candidates.cones) {
    const auto v = static_cast<size_t>(c.vertex);
    if (keep[v] != 0) {
      out.cones.push_back(c);
      cones.push_back({c.vertex, c.angle});
    } else {
      out.theta_hat[v] = given_theta[v];
    }
  }
  out.report["cones"] = std::move(cones);
  out.report["num_cones"] = out.cones.size();
  return out;
}

}  // namespace

Expected<PrunedCones> prune_auto_cones(const mesh::Mesh& mesh,
                                       const mesh::Topology& topo,
                                       const std::vector<double>& given_theta,
                                       const cone_placement::Settings& placement,
                                       const AutoConeOutcome& first,
                                       const Settings& settings,
                                       const scp::ProgressCallback& progress,
                                       const PruneNote& note) {
  const kernels::Timer timer;
  PrunedCones out;
  out.placed = first;
  const size_t n = first.cones.size();
  nlohmann::json pruning = {{"candidate_factor", kPruneCandidateFactor},
                            {"rounds_before_last", kPruneRounds},
                            {"kept", n}};
  auto finish = [&](const std::string& stop) {
    pruning["stop"] = stop;
    out.seconds = timer.seconds();
    pruning["seconds"] = out.seconds;  // candidates and rounds (the last run not included)
    out.placed.report["pruning"] = pruning;
    return out;
  };
  if (n == 0) return finish("no cones placed");
  cone_placement::Settings wide = placement;
  wide.max_cones = static_cast<int32_t>(
      std::min<size_t>(kPruneCandidateFactor * n, std::numeric_limits<int32_t>::max()));
  wide.cone_sigma = 1 + 1e-12;  // the count, not the range, stops this placement
  auto cand = place_auto_cones(mesh, topo, given_theta, wide, /*optimize_angles=*/true);
  if (!cand) return cand.error();
  std::vector<mesh::Index> current;
  for (const cone_placement::Cone& c : cand->cones) current.push_back(c.vertex);
  pruning["candidates"] = current.size();
  pruning["candidates_placement"] = {{"message", cand->report.value("message", std::string())},
                                     {"seconds", cand->report.value("seconds", 0.0)}};
  if (current.size() <= n) return finish("no more eligible vertices than the placed cones");

  // Geometric counts C (N/C)^(k/R), k < R, then the caller's N.
  std::vector<size_t> counts{current.size()};
  for (int32_t k = 1; k < kPruneRounds; ++k) {
    const double c = double(current.size());
    const auto next = static_cast<size_t>(
        std::lround(c * std::pow(double(n) / c, double(k) / double(kPruneRounds))));
    if (next < counts.back() && next > n) counts.push_back(next);
  }
  Eigen::VectorXd start = settings.scp.initial_metric;
  nlohmann::json rounds = nlohmann::json::array();
  for (size_t k = 0; k < counts.size(); ++k) {
    // The rounds may spend half of the time limit; the last run keeps the rest.
    const double left = kPruneTimeShare * settings.scp.time_limit_s - timer.seconds();
    if (!(left > 0)) {
      pruning["rounds"] = rounds;
      return finish("half the time limit spent before round " + std::to_string(k + 1) +
                    "; the plain placement is used");
    }
    if (note) {
      note("cone pruning: round " + std::to_string(k + 1) + " of " + std::to_string(counts.size()) +
           ", " + std::to_string(current.size()) + " free cones (" + std::to_string(n) +
           " kept at the end)");
    }
    const AutoConeOutcome round = restrict_to(*cand, first.report, given_theta, current);
    Settings rs = settings;
    rs.suggest_tightest_bound = false;
    rs.scp.initial_metric = start;
    rs.scp.time_limit_s = left;
    const kernels::Timer round_timer;
    auto rep = parametrize(mesh, topo, round.theta_hat, rs, progress);
    if (!rep) {
      pruning["rounds"] = rounds;
      return finish("round " + std::to_string(k + 1) + " failed: " + rep.error().message +
                    "; the plain placement is used");
    }
    rounds.push_back({{"cones", current.size()},
                      {"status", scp::to_string(rep->status)},
                      {"scp_iterations", rep->scp.iterations},
                      {"finisher", scp::to_string(rep->scp.finisher)},
                      {"max_sqrt_tau", rep->distortion.sqrt_tau.max},
                      {"seconds", round_timer.seconds()}});
    if (rep->scp.reason == scp::StopReason::kStopped) {
      pruning["rounds"] = rounds;
      return finish("stopped in round " + std::to_string(k + 1) + "; the plain placement is used");
    }
    const size_t next = k + 1 < counts.size() ? counts[k + 1] : n;
    current = keep_least_flat(topo, current, rep->final_targets, next);
    if (rep->status != Status::kError) start = rep->scp.e;
  }
  pruning["rounds"] = rounds;
  out.placed = restrict_to(*cand, first.report, given_theta, current);
  out.initial_metric = start;
  return finish("done");
}

}  // namespace bdflat::pipeline
