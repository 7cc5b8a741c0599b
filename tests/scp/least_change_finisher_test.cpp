// The least-change finisher of the SCP loop (scp::Settings::use_least_change,
// flatten/least_change.h) on the bumpy disk: accepted flat with the energy gate against the
// SCP iterate it started from, its flat metrics kept as the fallback when the gate rejects
// them, and the settings. Flatness is checked independently (scp::curvature_error).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "scp/bumpy_disk.h"
#include "scp/scp.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

using Disk = testing::ScpDisk;

}  // namespace

TEST_CASE("scp.least_change_finisher_keeps_the_iterate_energy") {
  Disk d;
  for (Variant v : {Variant::kV1, Variant::kV2}) {
    CAPTURE(variants::to_string(v));
    scp::Settings s;
    s.builder.variant = v;
    s.use_cetm = false;  // the least change is the only finisher
    s.endgame_threshold = 0.0;
    const auto in = d.input(v);
    auto sum = scp::minimize(in, s);
    REQUIRE(sum);
    INFO(sum->message);
    CHECK(sum->status == scp::Status::kFlat);
    CHECK(sum->finisher == scp::Finisher::kLeastChange);
    CHECK(std::string(scp::to_string(sum->finisher)) == "least_change");
    CHECK(scp::curvature_error(d.topo, sum->e, in.target_curvature, in.constrained) <= 1e-10);
    CHECK(sum->least_change_attempts >= 1);
    CHECK(sum->cetm_attempts == 0);
    // The accepted record is the last one; the SCP record before it is the start e_l.
    REQUIRE(sum->history.size() >= 2);
    const auto& last = sum->history.back();
    CHECK(last.kind == scp::Finisher::kLeastChange);
    CHECK(last.step == 1.0);
    CHECK(last.ipm_iterations >= 1);  // Gauss–Newton steps
    const scp::IterationRecord* start = nullptr;
    for (const auto& h : sum->history) {
      if (h.kind == scp::Finisher::kScp) start = &h;
    }
    REQUIRE(start != nullptr);
    CHECK(start->curvature_error > 1e-8);  // the SCP iterate was not flat yet
    CHECK(sum->final_energy <= s.least_change_max_energy_growth * start->energy);
    CHECK(sum->final_energy == doctest::Approx(last.energy));
    // Every attempt came after an SCP step that lowered E by < 0.1% (the energy had settled),
    // below 5% of the initial error (cetm_threshold_rel).
    double before = sum->initial_energy, prev = -1.0, err = sum->initial_curvature_error;
    int attempts = 0;
    for (const auto& h : sum->history) {
      if (h.kind == scp::Finisher::kLeastChange) {
        ++attempts;
        REQUIRE(prev >= 0.0);
        CHECK(prev >= (1.0 - 1e-3) * before);
        CHECK(err < s.cetm_threshold_rel * sum->initial_curvature_error);
      } else if (!h.is_cetm() && h.step > 0.0) {
        if (prev >= 0.0) before = prev;
        prev = h.energy;
        err = h.curvature_error;
      }
    }
    CHECK(attempts == sum->least_change_attempts);
  }
}

TEST_CASE("scp.least_change_results_rejected_for_energy_become_the_fallback") {
  // A gate no flat metric passes: every flat least-change metric is rejected; the run ends
  // not flat after 12 SCP iterations (SCP alone does not reach 1e-10 rad) and returns the
  // lowest-energy one.
  Disk d;
  scp::Settings s;
  s.use_cetm = false;
  s.endgame_threshold = 0.0;
  s.least_change_max_energy_growth = 1e-6;
  s.max_iterations = 12;
  const auto in = d.input(Variant::kV1);
  auto sum = scp::minimize(in, s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kFlat);
  CHECK(sum->finisher == scp::Finisher::kCetmFallback);
  CHECK(sum->reason == scp::StopReason::kMaxIterations);
  CHECK(scp::curvature_error(d.topo, sum->e, in.target_curvature, in.constrained) <= 1e-10);
  double lowest = 1e300;
  int rejected = 0;
  for (const auto& h : sum->history) {
    if (h.kind != scp::Finisher::kLeastChange) continue;
    CHECK(h.step == 0.0);
    if (h.status_text().find("energy grows") != std::string::npos) {
      ++rejected;
      lowest = std::min(lowest, h.energy);
    }
  }
  REQUIRE(rejected >= 1);
  CHECK(sum->fallback_energy == lowest);
  CHECK(sum->final_energy == doctest::Approx(lowest));
  CHECK(sum->iterate_curvature_error > s.flat_tol_abs);  // it replaced a non-flat iterate
  CHECK(sum->fallback_iteration >= 1);
  CHECK(sum->message.find("returned the least-change fallback") != std::string::npos);
}

TEST_CASE("scp.least_change_settings_validation") {
  scp::Settings s;
  CHECK(s.validate());
  s.least_change_max_energy_growth = 0.0;
  CHECK_FALSE(s.validate());
  s = scp::Settings{};
  s.least_change.max_ratio = 2.0;
  auto st = s.validate();
  REQUIRE_FALSE(st);
  CHECK(st.error().message.find("scp.least_change") != std::string::npos);
}
