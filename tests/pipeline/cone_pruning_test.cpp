// Cone pruning (pipeline/cone_pruning.h): the choice of the kept cones against a ranking
// computed here, one cone kept per component, and the rounds on a closed mesh checked
// independently: the warm start is the flat metric of the last round (curvature computed
// from it: zero away from that round's cones), the kept cones are the placement's candidates
// whose angles in that metric are least flat, and the last run with them is flat.
#include "pipeline/cone_pruning.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "curvature/curvature.h"
#include "io/cones.h"
#include "io/read_mesh.h"

using namespace bdflat;

namespace {

const std::string kPruneData = BDFLAT_TEST_DATA_DIR;
constexpr double kPruneTwoPi = 2 * 3.14159265358979323846;

// Two disjoint tetrahedra: vertices 0-3 and 4-7.
mesh::Topology two_tetrahedra() {
  mesh::Mesh m;
  for (int c = 0; c < 2; ++c) {
    const double x = 3.0 * c;
    m.positions.push_back({x, 0, 0});
    m.positions.push_back({x + 1, 0, 0});
    m.positions.push_back({x, 1, 0});
    m.positions.push_back({x, 0, 1});
    const mesh::Index o = 4 * c;
    m.faces.push_back({o + 0, o + 2, o + 1});
    m.faces.push_back({o + 0, o + 1, o + 3});
    m.faces.push_back({o + 0, o + 3, o + 2});
    m.faces.push_back({o + 1, o + 2, o + 3});
  }
  auto t = mesh::build_topology(m);
  REQUIRE(t);
  return *t;
}

}  // namespace

TEST_CASE("pipeline.keep_least_flat_ranks_by_angle_and_keeps_one_per_component") {
  const mesh::Topology topo = two_tetrahedra();
  REQUIRE(topo.num_components == 2);
  std::vector<double> angle(8, kPruneTwoPi);
  angle[0] = kPruneTwoPi - 0.5;   // |2π − angle|: 0.5
  angle[1] = kPruneTwoPi + 0.9;   // 0.9
  angle[2] = kPruneTwoPi - 0.9;   // 0.9 (tie with 1: the earlier candidate first)
  angle[3] = kPruneTwoPi + 0.1;   // 0.1
  angle[5] = kPruneTwoPi - 0.05;  // 0.05, the only candidate of the second tetrahedron
  const std::vector<mesh::Index> cand{3, 2, 0, 5, 1};
  // keep 2: the tie 2, 1 (2 is earlier among the candidates) ... but the second component
  // needs one: 5, plus the least flat, 2.
  CHECK(pipeline::keep_least_flat(topo, cand, angle, 2) == std::vector<mesh::Index>{2, 5});
  CHECK(pipeline::keep_least_flat(topo, cand, angle, 3) == std::vector<mesh::Index>{2, 5, 1});
  CHECK(pipeline::keep_least_flat(topo, cand, angle, 4) == std::vector<mesh::Index>{2, 0, 5, 1});
  // fewer than the components: still one per component.
  CHECK(pipeline::keep_least_flat(topo, cand, angle, 1) == std::vector<mesh::Index>{2, 5});
  CHECK(pipeline::keep_least_flat(topo, cand, angle, 9) == cand);
}

TEST_CASE("pipeline.cone_pruning_rounds_on_a_closed_mesh") {
  auto m = io::load_mesh(kPruneData + "/cube_grid.obj");
  REQUIRE(m);
  const mesh::Topology& topo = m->topology;
  const std::vector<double> given = io::flat_interior_targets(topo);
  cone_placement::Settings placement;
  auto first = pipeline::place_auto_cones(m->mesh, topo, given, placement, true);
  REQUIRE(first);
  const size_t n = first->cones.size();
  REQUIRE(n >= 3);
  pipeline::Settings s;
  std::vector<std::string> notes;
  auto pruned = pipeline::prune_auto_cones(m->mesh, topo, given, placement, *first, s, {},
                                           [&](const std::string& l) { notes.push_back(l); });
  REQUIRE(pruned);
  const nlohmann::json& pr = pruned->placed.report.at("pruning");
  INFO(pr.dump());
  REQUIRE(pr.at("stop") == "done");
  const auto c = pr.at("candidates").get<size_t>();
  // 2N, unless the greedy meets its range first (the cube's 8 corners make it exactly flat).
  CHECK(c <= pipeline::kPruneCandidateFactor * n);
  CHECK(c > n);
  // The schedule: c (n/c)^(k/3), k = 0, 1, 2 (cube_grid: 8, 7, 6 for n = 5).
  std::vector<size_t> counts;
  for (int k = 0; k < pipeline::kPruneRounds; ++k) {
    const auto x = static_cast<size_t>(std::lround(
        double(c) * std::pow(double(n) / double(c), k / double(pipeline::kPruneRounds))));
    if (counts.empty() || (x < counts.back() && x > n)) counts.push_back(x);
  }
  const size_t mid = counts.back();  // the last round's free cones
  REQUIRE(pr.at("rounds").size() == counts.size());
  for (size_t i = 0; i < counts.size(); ++i) CHECK(pr["rounds"][i]["cones"] == counts[i]);
  CHECK(notes.size() == counts.size());
  for (const auto& r : pr["rounds"]) CHECK(r["status"] == "flat");

  // The candidates are the greedy's first 2N cones, so the plain placement's come first.
  cone_placement::Settings wide = placement;
  wide.max_cones = static_cast<int32_t>(c);
  wide.cone_sigma = 1 + 1e-12;
  auto cand = pipeline::place_auto_cones(m->mesh, topo, given, wide, true);
  REQUIRE(cand);
  REQUIRE(cand->cones.size() == c);
  for (size_t i = 0; i < n; ++i) CHECK(cand->cones[i].vertex == first->cones[i].vertex);

  // The warm start is flat except at the last round's `mid` free cones, all candidates.
  const Eigen::VectorXd& e = pruned->initial_metric;
  REQUIRE(e.size() == topo.num_edges);
  const Eigen::VectorXd k = curvature::gaussian_curvature(topo, e);
  std::set<mesh::Index> candidates;
  for (const auto& cc : cand->cones) candidates.insert(cc.vertex);
  std::vector<std::pair<double, mesh::Index>> curved;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (std::fabs(k[v]) > 1e-8) {
      CHECK(candidates.count(v) == 1);
      curved.emplace_back(std::fabs(k[v]), v);
    }
  }
  CHECK(curved.size() <= mid);
  // The kept cones: N of them, the least flat in that metric.
  REQUIRE(pruned->placed.cones.size() == n);
  std::sort(curved.rbegin(), curved.rend());
  std::set<mesh::Index> kept;
  for (const auto& kc : pruned->placed.cones) kept.insert(kc.vertex);
  for (size_t i = 0; i < std::min(n, curved.size()); ++i) CHECK(kept.count(curved[i].second) == 1);
  size_t free_targets = 0;
  for (double t : pruned->placed.theta_hat) free_targets += std::isnan(t) ? 1 : 0;
  CHECK(free_targets == n);

  // The last run, as the callers do it.
  s.scp.initial_metric = e;
  auto rep = pipeline::parametrize(m->mesh, topo, pruned->placed.theta_hat, s);
  REQUIRE(rep);
  INFO(rep->message);
  CHECK(rep->status == pipeline::Status::kFlat);
  CHECK(rep->num_free_cones <= static_cast<int32_t>(n));
  CHECK(rep->flips == 0);
}

// The rounds may use half of the time limit: with a limit far below one round the plain
// placement is kept, without a warm start, and the report says why.
TEST_CASE("pipeline.cone_pruning_keeps_the_plain_placement_out_of_time") {
  auto m = io::load_mesh(kPruneData + "/cube_grid.obj");
  REQUIRE(m);
  const std::vector<double> given = io::flat_interior_targets(m->topology);
  cone_placement::Settings placement;
  auto first = pipeline::place_auto_cones(m->mesh, m->topology, given, placement, true);
  REQUIRE(first);
  pipeline::Settings s;
  s.scp.time_limit_s = 1e-9;
  auto pruned = pipeline::prune_auto_cones(m->mesh, m->topology, given, placement, *first, s);
  REQUIRE(pruned);
  const nlohmann::json& pr = pruned->placed.report.at("pruning");
  INFO(pr.dump());
  CHECK(pr.at("stop").get<std::string>().find("half the time limit") != std::string::npos);
  CHECK(pr.at("rounds").empty());
  CHECK(pruned->initial_metric.size() == 0);
  REQUIRE(pruned->placed.theta_hat.size() == first->theta_hat.size());
  for (size_t v = 0; v < first->theta_hat.size(); ++v) {  // NaN = free: the placed cones
    const double a = pruned->placed.theta_hat[v], b = first->theta_hat[v];
    CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
  }
  REQUIRE(pruned->placed.cones.size() == first->cones.size());
  for (size_t i = 0; i < first->cones.size(); ++i) {
    CHECK(pruned->placed.cones[i].vertex == first->cones[i].vertex);
  }
}
