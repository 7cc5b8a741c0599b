// The flat CETM fallback (scp::Settings::cetm_fallback) and the endgame stall rule
// (Settings::endgame_stall_steps) on the bumpy disk in V4 (σb ≥ 1 [CLW16 §8.1]), where a
// uniformly scaled CETM metric [§8.2] is always inside the bounds: with a tiny energy gate
// every CETM result is rejected, so a run that ends not flat must return the fallback.
// Flatness and bounds are checked independently (curvature_error, metric::distortion).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "metric/triangle_metric.h"
#include "scp/bumpy_disk.h"
#include "scp/scp.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

using Disk = testing::ScpDisk;

// CETM from e0 at once (gates wide open), every CETM result rejected by the energy gate,
// no endgame, 2 SCP iterations: SCP alone does not flatten the disk in 2.
scp::Settings gated() {
  scp::Settings s;
  s.builder.variant = Variant::kV4;
  s.cetm_threshold = s.cetm_threshold_rel = 10.0;
  s.cetm_max_energy_growth = 1e-6;
  s.use_least_change = false;  // CETM's fallback (least_change_fallback_test covers its own)
  s.endgame_threshold = 0.0;
  s.max_iterations = 2;
  s.flat_descent = false;  // the fallback as it is (flat_descent_test covers the descent)
  return s;
}

}  // namespace

TEST_CASE("scp.cetm_fallback_returns_a_flat_metric_inside_the_bounds") {
  Disk d;
  const auto in = d.input(Variant::kV4);
  scp::Settings s = gated();
  auto on = scp::minimize(in, s);
  s.cetm_fallback = false;
  auto off = scp::minimize(in, s);
  REQUIRE(on);
  REQUIRE(off);
  INFO(on->message);
  // Off: the partial result, not flat.
  CHECK(off->status == scp::Status::kNotFlat);
  CHECK(off->finisher == scp::Finisher::kNone);
  CHECK(off->fallback_iteration == -1);
  CHECK(off->final_curvature_error > 1e-6);
  CHECK_FALSE(off->cetm_accepted);
  // On: the same run up to its end, then the fallback, flat and inside σb ≥ 1.
  CHECK(on->status == scp::Status::kFlat);
  CHECK(on->reason == scp::StopReason::kMaxIterations);
  CHECK(on->finisher == scp::Finisher::kCetmFallback);
  CHECK(std::string(scp::to_string(on->finisher)) == "cetm_fallback");
  CHECK_FALSE(on->cetm_accepted);
  CHECK(on->iterations == off->iterations);
  CHECK(on->message.find("returned the CETM fallback") != std::string::npos);
  CHECK(scp::curvature_error(d.topo, on->e, in.target_curvature, in.constrained) <= 1e-10);
  CHECK(on->final_curvature_error <= 1e-10);
  const testing::V4Check fb = v4_check(d, on->e);
  CHECK(fb.violation <= 1e-6);
  CHECK(on->fallback_energy == doctest::Approx(fb.energy).epsilon(1e-9));
  CHECK(on->final_energy == doctest::Approx(fb.energy).epsilon(1e-9));
  // The replaced iterate is the one the fallback-off run returns.
  CHECK(on->iterate_curvature_error == off->final_curvature_error);
  CHECK(on->iterate_energy == doctest::Approx(v4_check(d, off->e).energy).epsilon(1e-9));
  // Lowest energy among the CETM results rejected for energy; the last record says so.
  double lowest = 1e300;
  int kept = 0;
  for (const auto& h : on->history) {
    if (h.kind == scp::Finisher::kCetm &&
        h.status_text().find("energy grows") != std::string::npos) {
      lowest = std::min(lowest, h.energy);
      ++kept;
    }
  }
  MESSAGE(kept << " CETM results rejected for energy; fallback E " << on->fallback_energy
               << ", iterate E " << on->iterate_energy);
  REQUIRE(kept >= 1);
  CHECK(on->fallback_energy == lowest);
  REQUIRE_FALSE(on->history.empty());
  CHECK(on->history.back().kind == scp::Finisher::kCetmFallback);
  CHECK(on->history.back().curvature_error == on->final_curvature_error);
  CHECK(on->history.back().status_text().find("cetm_fallback") != std::string::npos);
}

TEST_CASE("scp.cetm_fallback_is_not_used_when_the_run_ends_flat") {
  // Endgame on (default): the disk ends flat by its own steps; the fallback stays unused.
  Disk d;
  scp::Settings s = gated();
  s.endgame_threshold = 0.017453292519943295;
  s.max_iterations = 50;
  auto r = scp::minimize(d.input(Variant::kV4), s);
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->status == scp::Status::kFlat);
  CHECK(r->fallback_iteration >= 1);              // kept, ...
  CHECK(r->finisher == scp::Finisher::kEndgame);  // ... but the endgame finished
  CHECK(std::isnan(r->iterate_energy));
  CHECK_FALSE(r->history.back().kind == scp::Finisher::kCetmFallback);
}

TEST_CASE("scp.endgame_stall_rule") {
  // A constructed stall: with endgame_stall_fraction 1 − 1e-9 every step is "slow" (it would
  // have to lower the error 1e9-fold), and k = 1: the first endgame step stalls.
  Disk d;
  const auto in = d.input(Variant::kV4);
  scp::Settings s = gated();
  s.endgame_threshold = 0.017453292519943295;
  s.max_iterations = 50;
  s.endgame_stall_steps = 1;
  s.endgame_stall_fraction = 1.0 - 1e-9;
  SUBCASE("with a fallback the run finishes with it at once") {
    auto r = scp::minimize(in, s);
    REQUIRE(r);
    INFO(r->message);
    CHECK(r->reason == scp::StopReason::kStalled);
    CHECK(r->status == scp::Status::kFlat);
    CHECK(r->finisher == scp::Finisher::kCetmFallback);
    CHECK(r->endgame_stalls == 1);
    CHECK(v4_check(d, r->e).violation <= 1e-6);
    CHECK(scp::curvature_error(d.topo, r->e, in.target_curvature, in.constrained) <= 1e-10);
    // History: ... one stalled endgame step, one more CETM attempt, the fallback record.
    int stalled_at = -1;
    for (size_t k = 0; k < r->history.size(); ++k) {
      if (r->history[k].stalled) stalled_at = static_cast<int>(k);
    }
    REQUIRE(stalled_at >= 0);
    CHECK(r->history[stalled_at].kind == scp::Finisher::kEndgame);
    CHECK(r->history[stalled_at].status_text().find("stalled") != std::string::npos);
    REQUIRE(r->history.size() == static_cast<size_t>(stalled_at) + 3);
    CHECK(r->history[stalled_at + 1].is_cetm());
    CHECK(r->history[stalled_at + 2].kind == scp::Finisher::kCetmFallback);
  }
  SUBCASE("without a fallback: the [CLW16] subproblem, and its stall ends the run") {
    s.cetm_fallback = false;
    auto r = scp::minimize(in, s);
    REQUIRE(r);
    INFO(r->message);
    CHECK(r->reason == scp::StopReason::kStalled);
    CHECK(r->status == scp::Status::kNotFlat);
    CHECK(r->finisher == scp::Finisher::kNone);
    CHECK(r->endgame_stalls == 1);
    CHECK(r->message.find("after the endgame had stalled") != std::string::npos);
    std::vector<size_t> stalls;
    for (size_t k = 0; k < r->history.size(); ++k) {
      if (r->history[k].stalled) stalls.push_back(k);
    }
    REQUIRE(stalls.size() == 2);
    CHECK(r->history[stalls[0]].kind == scp::Finisher::kEndgame);
    CHECK(r->history[stalls[0] + 1].is_cetm());  // CETM tried once more from the stalled metric
    CHECK_FALSE(r->history[stalls[1]].kind == scp::Finisher::kEndgame);
    CHECK(stalls[1] == r->history.size() - 1);
    CHECK(v4_check(d, r->e).violation <= 1e-6);
  }
  SUBCASE("off (0 steps): the endgame runs to flat") {
    s.endgame_stall_steps = 0;
    auto r = scp::minimize(in, s);
    REQUIRE(r);
    CHECK(r->status == scp::Status::kFlat);
    CHECK(r->finisher == scp::Finisher::kEndgame);
    CHECK(r->endgame_stalls == 0);
  }
}

TEST_CASE("scp.endgame_stall_settings_validation") {
  scp::Settings s;
  CHECK(s.validate());
  s.endgame_stall_steps = -1;
  CHECK_FALSE(s.validate());
  s = {};
  for (double f : {0.0, 1.0, -0.5, std::nan("")}) {
    s.endgame_stall_fraction = f;
    auto st = s.validate();
    REQUIRE_FALSE(st);
    CHECK(st.error().message.find("endgame_stall_fraction") != std::string::npos);
  }
}
