// scp::Settings::initial_metric (warm start: resuming a stopped run reproduces the
// uninterrupted one; bad starts are rejected with the reason) and the endgame
// (Settings::endgame_threshold): minimal-change steps [CLW16 §7.1 linearization] that keep
// every iterate inside the bounds and converge quadratically, checked on the bumpy disk.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "metric/triangle_metric.h"
#include "scp/bumpy_disk.h"
#include "scp/scp.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

using Disk = testing::ScpDisk;

// Largest relative violation of the σ bounds, from metric::distortion(l0, l) directly.
double violation(const Disk& d, const variants::BuilderInput& in, const Eigen::VectorXd& e) {
  double worst = -1.0;
  for (mesh::Index f = 0; f < d.topo.num_faces; ++f) {
    const auto dist = metric::distortion(curvature::face_squared_lengths(d.topo, d.e0, f),
                                         curvature::face_squared_lengths(d.topo, e, f));
    if (!dist.valid) return 1e300;
    const auto& fb = in.bounds[static_cast<size_t>(f)];
    if (fb.has_sigma_a()) worst = std::max(worst, dist.sigma_a_sq / fb.max_sigma_a_sq - 1);
    if (fb.has_sigma_b()) worst = std::max(worst, 1 - dist.sigma_b_sq / fb.min_sigma_b_sq);
  }
  return worst;
}

}  // namespace

TEST_CASE("scp.warm_start_resumes_the_run") {
  // Without finishers and endgame the run is a pure function of the iterate (λ, tolerances
  // and the line search depend only on e_l), so 3 + (resumed) N iterations = 3 + N in one go.
  Disk d;
  scp::Settings s;
  s.builder.variant = Variant::kV2;
  s.use_cetm = false;
  s.use_least_change = false;
  s.endgame_threshold = 0.0;
  s.max_iterations = 6;
  auto full = scp::minimize(d.input(Variant::kV2), s);
  s.max_iterations = 3;
  auto first = scp::minimize(d.input(Variant::kV2), s);
  REQUIRE(full);
  REQUIRE(first);
  REQUIRE(first->iterations == 3);
  s.initial_metric = first->e;
  auto resumed = scp::minimize(d.input(Variant::kV2), s);
  REQUIRE(resumed);
  INFO(resumed->message);
  CHECK(resumed->initial_curvature_error == first->final_curvature_error);
  REQUIRE(resumed->iterations == 3);
  CHECK(resumed->final_curvature_error < first->final_curvature_error);
  CHECK(resumed->final_curvature_error ==
        doctest::Approx(full->final_curvature_error).epsilon(1e-6));
  CHECK((resumed->e - full->e).cwiseQuotient(full->e).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("scp.warm_start_near_flat_goes_to_cetm_at_once") {
  // A start below the CETM gate (min(1°, 5% of e0's error)) is finished by CETM before any
  // SCP step: from e0 that gate alone keeps CETM out of iteration 0, from a nearly flat
  // initial metric (a flat result, perturbed by 1e-6 relative) nothing else does.
  Disk d;
  const auto in = d.input(Variant::kV1);
  auto flat = scp::minimize(in, {});
  REQUIRE(flat);
  REQUIRE(flat->status == scp::Status::kFlat);
  REQUIRE(flat->iterations >= 1);
  Eigen::VectorXd x = flat->e;
  for (Eigen::Index k = 0; k < x.size(); ++k) x[k] *= 1.0 + 1e-6 * std::sin(1.7 * double(k));
  scp::Settings s;
  s.initial_metric = x;
  auto r = scp::minimize(in, s);
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->initial_curvature_error > 1e-10);  // not flat as given
  CHECK(r->initial_curvature_error < 1e-3);
  CHECK(r->status == scp::Status::kFlat);
  CHECK(r->iterations == 0);
  CHECK(r->finisher == scp::Finisher::kCetm);
  CHECK(r->final_energy <= 1.05 * r->initial_energy);
}

TEST_CASE("scp.warm_start_rejects_bad_starts") {
  Disk d;
  scp::Settings s;
  s.builder.variant = Variant::kV4;  // σb ≥ 1
  auto msg = [&](const Eigen::VectorXd& x) {
    s.initial_metric = x;
    auto r = scp::minimize(d.input(Variant::kV4), s);
    REQUIRE_FALSE(r.has_value());
    CHECK(r.error().code == ErrorCode::kInvalidArgument);
    return r.error().message;
  };
  CHECK(msg(d.e0.head(3)).find("3 values for") != std::string::npos);
  Eigen::VectorXd x = d.e0;
  x[4] = -1.0;
  CHECK(msg(x).find("edge 4 has squared length -1") != std::string::npos);
  x[4] = std::nan("");
  CHECK(msg(x).find("must be finite") != std::string::npos);
  x = d.e0;
  x[0] = 100.0 * d.e0.maxCoeff();
  CHECK(msg(x).find("triangle inequality") != std::string::npos);
  CHECK(msg(0.5 * d.e0).find("outside the bounds of variant v4") != std::string::npos);
  // Inside the bounds (scaled up: σb = √2 ≥ 1) it starts there.
  s.initial_metric = 2.0 * d.e0;
  auto ok = scp::minimize(d.input(Variant::kV4), s);
  REQUIRE(ok);
  CHECK(ok->status == scp::Status::kFlat);
}

TEST_CASE("scp.endgame_converges_quadratically_inside_the_bounds") {
  Disk d;
  for (Variant v : {Variant::kV2, Variant::kV4}) {
    CAPTURE(variants::to_string(v));
    scp::Settings s;
    s.builder.variant = v;
    s.use_cetm = false;  // the endgame is the finisher
    s.use_least_change = false;
    s.record_iterates = true;
    const auto in = d.input(v);
    auto sum = scp::minimize(in, s);
    REQUIRE(sum);
    INFO(sum->message);
    CHECK(sum->status == scp::Status::kFlat);
    std::vector<double> errs;  // the error before and after each endgame step
    for (size_t k = 0; k < sum->history.size(); ++k) {
      const auto& h = sum->history[k];
      if (h.kind != scp::Finisher::kEndgame) continue;
      if (errs.empty()) errs.push_back(sum->history[k - 1].curvature_error);
      CHECK(h.step == 1.0);  // the minimal change needs no backtracking
      errs.push_back(h.curvature_error);
    }
    std::string trace;
    for (double x : errs) {
      trace += ' ';
      trace += std::to_string(x);
    }
    MESSAGE("endgame errors" << trace);
    REQUIRE(errs.size() >= 2);
    CHECK(errs.front() < s.endgame_threshold);
    for (size_t k = 1; k < errs.size(); ++k) {
      CAPTURE(errs[k - 1]);
      CHECK(errs[k] <= std::max(50.0 * errs[k - 1] * errs[k - 1], 1e-9));  // quadratic
    }
    CHECK(errs.size() <= 6);
    for (const auto& e : sum->iterates) CHECK(violation(d, in, e) <= 1e-6);
  }
}
