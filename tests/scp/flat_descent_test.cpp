// Flat descent (scp::Settings::flat_descent, flat_descent.cpp) at the end of a run that is not
// flat: the bumpy disk in V4 (σb ≥ 1) with the stall rule made to fire at the first endgame
// step and no fallback kept, so the run stops not flat with iterations to spare. With the
// descent: the conformal flat metric of e0 (CETM, best uniform scale) starts it, and every
// descent step is flat, inside the bounds and lowers the energy; all checked independently of
// the loop (curvature_error, metric::distortion).
#include <doctest/doctest.h>

#include <algorithm>
#include <string>

#include "metric/triangle_metric.h"
#include "scp/bumpy_disk.h"
#include "scp/scp.h"

using namespace bdflat;
using variants::Variant;

namespace {

scp::Settings stalls_not_flat() {
  scp::Settings s;
  s.builder.variant = Variant::kV4;
  s.cetm_threshold = s.cetm_threshold_rel = 10.0;
  s.cetm_max_energy_growth = 1e-6;  // every CETM result rejected ...
  s.cetm_fallback = false;          // ... and none kept
  s.use_least_change = false;
  s.max_iterations = 50;
  s.endgame_stall_steps = 1;  // every step is slow: the endgame and the [CLW16] steps stall
  s.endgame_stall_fraction = 1.0 - 1e-9;
  return s;
}

// Checks the descent records history[first, end) of r, which start from energy `from`: each
// is a flat-descent record at a flat metric, each accepted one lowers the energy; then the
// result from scratch: flat, inside σb ≥ 1, its energy the last accepted record's and below
// `from`. Returns the number of accepted steps.
int32_t check_descent(const testing::ScpDisk& d,
                      const variants::BuilderInput& in,
                      const scp::Summary& r,
                      size_t first,
                      double from) {
  int32_t accepted = 0;
  double energy = from;
  for (size_t j = first; j < r.history.size(); ++j) {
    const scp::IterationRecord& h = r.history[j];
    CAPTURE(j);
    CHECK(h.kind == scp::Finisher::kFlatDescent);
    CHECK(h.curvature_error <= 1e-10);
    if (h.step > 0.0) {
      CHECK(h.energy < energy);
      energy = h.energy;
      ++accepted;
    }
  }
  CHECK(scp::curvature_error(d.topo, r.e, in.target_curvature, in.constrained) <= 1e-10);
  const testing::V4Check c = v4_check(d, r.e);
  CHECK(c.violation <= 1e-6);
  CHECK(c.energy == doctest::Approx(r.final_energy).epsilon(1e-9));
  CHECK(r.final_energy == doctest::Approx(energy).epsilon(1e-12));
  CHECK(r.final_energy < from);
  return accepted;
}

}  // namespace

TEST_CASE("scp.flat_descent_from_the_conformal_start") {
  testing::ScpDisk d;
  const auto in = d.input(Variant::kV4);
  scp::Settings s = stalls_not_flat();
  s.flat_descent = false;
  auto off = scp::minimize(in, s);
  s.flat_descent = true;
  auto on = scp::minimize(in, s);
  REQUIRE(off);
  REQUIRE(on);
  INFO(on->message);
  CHECK(off->status == scp::Status::kNotFlat);
  CHECK(off->reason == scp::StopReason::kStalled);
  CHECK(on->reason == scp::StopReason::kStalled);  // the SCP part is the same run
  CHECK(on->status == scp::Status::kFlat);
  CHECK(on->finisher == scp::Finisher::kFlatDescent);
  CHECK(std::string(scp::to_string(on->finisher)) == "flat_descent");
  REQUIRE(on->flat_descent_steps >= 1);
  // History after the SCP part: the conformal start, the fallback record, the descent steps
  // (each an SCP iteration; the last may be the rejected one that ends the descent).
  const size_t k = off->history.size();
  REQUIRE(on->history.size() >= k + 3);
  const auto tried = static_cast<int32_t>(on->history.size() - k - 2);
  CHECK(on->iterations == off->iterations + tried);
  const scp::IterationRecord& start = on->history[k];
  CHECK(start.kind == scp::Finisher::kCetm);
  CHECK(start.status_text().find("conformal start from e0: flat, kept") != std::string::npos);
  CHECK(start.curvature_error <= 1e-10);
  CHECK(on->history[k + 1].kind == scp::Finisher::kCetmFallback);
  const int32_t accepted = check_descent(d, in, *on, k + 2, start.energy);
  CHECK(accepted == on->flat_descent_steps);
  CHECK(tried - accepted <= 1);
}

TEST_CASE("scp.flat_descent_needs_an_iteration_left") {
  // Stopped by max_iterations: no budget for the conformal start or a descent step, so the
  // run ends not flat as without the descent (no fallback is kept here).
  testing::ScpDisk d;
  scp::Settings s = stalls_not_flat();
  s.endgame_stall_steps = 0;
  s.max_iterations = 2;
  auto r = scp::minimize(d.input(Variant::kV4), s);
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->reason == scp::StopReason::kMaxIterations);
  CHECK(r->status == scp::Status::kNotFlat);
  CHECK(r->flat_descent_steps == 0);
  for (const auto& h : r->history) CHECK(h.kind != scp::Finisher::kFlatDescent);
}

TEST_CASE("scp.polish_after_a_flat_finish") {
  // Settings::polish: a run that ends flat takes flat-descent steps from its result. CETM is
  // made to finish at once (any error, any energy), so the flat result sits well above the
  // flat optimum; the polished run has the same SCP part, then steps that are each flat,
  // inside the bounds and lower in energy, checked from scratch.
  testing::ScpDisk d;
  const auto in = d.input(Variant::kV4);
  scp::Settings s;
  s.builder.variant = Variant::kV4;
  s.cetm_threshold = s.cetm_threshold_rel = 10.0;
  s.cetm_max_energy_growth = 1e6;
  s.use_least_change = false;
  REQUIRE(s.validate());
  auto plain = scp::minimize(in, s);
  s.polish = true;
  auto polished = scp::minimize(in, s);
  REQUIRE(plain);
  REQUIRE(polished);
  INFO(polished->message);
  REQUIRE(plain->status == scp::Status::kFlat);
  CHECK(plain->finisher == scp::Finisher::kCetm);
  CHECK(plain->flat_descent_steps == 0);
  REQUIRE(polished->status == scp::Status::kFlat);
  CHECK(polished->finisher == scp::Finisher::kFlatDescent);
  REQUIRE(polished->flat_descent_steps >= 1);
  const size_t k = plain->history.size();
  REQUIRE(polished->history.size() > k);
  for (size_t j = 0; j < k; ++j) {
    CHECK(polished->history[j].energy == plain->history[j].energy);  // the same run up to here
  }
  CHECK(check_descent(d, in, *polished, k, plain->final_energy) == polished->flat_descent_steps);
  // Off by default: the plain run is what the defaults give.
  CHECK_FALSE(scp::Settings{}.polish);
}

TEST_CASE("scp.flat_descent_without_headway_restarts_from_the_conformal_start") {
  // With the fallback kept (a CETM metric of the nearly flat last iterate, E below the
  // conformal start's), the descent from it gains < 1% and ends; the descent then starts again
  // from the conformal start (E higher) and the lower end is returned. Every descent record is
  // flat; the result is checked from scratch (flat, inside σb ≥ 1, its energy).
  testing::ScpDisk d;
  const auto in = d.input(Variant::kV4);
  scp::Settings s = stalls_not_flat();
  s.cetm_fallback = true;
  auto r = scp::minimize(in, s);
  REQUIRE(r);
  INFO(r->message);
  REQUIRE(r->status == scp::Status::kFlat);
  CHECK(r->finisher == scp::Finisher::kFlatDescent);
  CHECK(r->message.find("returned the CETM fallback") != std::string::npos);
  CHECK(r->message.find("from the conformal start") != std::string::npos);
  // The descent records in two runs: the second starts above where the first ended.
  size_t first = r->history.size();
  for (size_t j = 0; j < r->history.size(); ++j) {
    if (r->history[j].kind == scp::Finisher::kFlatDescent) {
      first = std::min(first, j);
    }
  }
  REQUIRE(first < r->history.size());
  int32_t accepted[2] = {0, 0}, run = 0;
  double energy = r->fallback_energy, first_end = r->fallback_energy;
  for (size_t j = first; j < r->history.size(); ++j) {
    const scp::IterationRecord& h = r->history[j];
    CAPTURE(j);
    CHECK(h.kind == scp::Finisher::kFlatDescent);
    CHECK(h.curvature_error <= 1e-10);
    if (h.step == 0.0) continue;
    if (h.energy >= energy) {  // the conformal start's run
      ++run;
      REQUIRE(run == 1);
      first_end = energy;
    }
    energy = h.energy;
    ++accepted[run];
  }
  REQUIRE(run == 1);
  CHECK(accepted[0] >= 1);
  CHECK(first_end > (1.0 - 1e-2) * r->fallback_energy);  // no headway
  // The lower end is returned, with the step count of its own descent.
  CHECK(r->final_energy == std::min(first_end, energy));
  CHECK(r->flat_descent_steps == (energy < first_end ? accepted[1] : accepted[0]));
  CHECK(scp::curvature_error(d.topo, r->e, in.target_curvature, in.constrained) <= 1e-10);
  const testing::V4Check c = v4_check(d, r->e);
  CHECK(c.violation <= 1e-6);
  CHECK(c.energy == doctest::Approx(r->final_energy).epsilon(1e-9));
}
