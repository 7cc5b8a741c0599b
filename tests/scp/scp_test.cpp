// SCP loop [CLW16 §7.2, §8.2]: flattening a bumpy disk with every variant, every iterate
// inside the bounds (checked with metric::distortion), the already-flat case, stopping
// rules and settings validation.
#include "scp/scp.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesh/topology.h"
#include "metric/triangle_metric.h"
#include "scp/bumpy_disk.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

using Disk = testing::ScpDisk;

// Largest relative bound violation over faces, from metric::distortion(l0, l1) directly.
double violation(const Disk& d,
                 const std::vector<variants::FaceBounds>& b,
                 const Eigen::VectorXd& e) {
  double worst = -1.0;
  for (mesh::Index f = 0; f < d.topo.num_faces; ++f) {
    const auto dist = metric::distortion(curvature::face_squared_lengths(d.topo, d.e0, f),
                                         curvature::face_squared_lengths(d.topo, e, f));
    if (!dist.valid) return 1e300;
    const auto& fb = b[static_cast<size_t>(f)];
    if (fb.has_sigma_a()) worst = std::max(worst, dist.sigma_a_sq / fb.max_sigma_a_sq - 1);
    if (fb.has_sigma_b()) worst = std::max(worst, 1 - dist.sigma_b_sq / fb.min_sigma_b_sq);
    if (fb.has_k()) worst = std::max(worst, dist.K * dist.K / fb.max_k_sq - 1);
  }
  return worst;
}

}  // namespace

TEST_CASE("scp.flattens_disk_every_variant_within_bounds") {
  Disk d;
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV3, Variant::kV4, Variant::kV5}) {
    for (bool cetm : {true, false}) {
      const std::string name = variants::to_string(v);
      CAPTURE(name);
      CAPTURE(cetm);
      scp::Settings s;
      s.builder.variant = v;
      s.use_cetm = cetm;
      s.record_iterates = true;
      // A K bound on top of every variant's defaults (loose enough to stay feasible).
      const variants::FaceBounds user{variants::kNoUpperBound, 0.0, 1.5 * 1.5};
      auto in = d.input(v, user);
      const auto bounds = in.bounds;
      if (!cetm) s.max_iterations = 25;
      auto sum = scp::minimize(in, s);
      REQUIRE(sum);
      INFO(sum->message);
      CHECK(sum->initial_curvature_error > 0.05);
      const double err = scp::curvature_error(d.topo, sum->e, in.target_curvature, in.constrained);
      CHECK(err == doctest::Approx(sum->final_curvature_error));
      if (cetm) {
        CHECK(sum->status == scp::Status::kFlat);
        CHECK(err <= 1e-10);
        // A finisher is accepted (CETM for V4: after the uniform rescale into σb ≥ 1).
        CHECK((sum->finisher == scp::Finisher::kCetm ||
               sum->finisher == scp::Finisher::kLeastChange));
      } else {
        // Pure SCP: fast decrease; the last digits are limited by the IPM's accuracy at
        // large λ (the paper always finishes with CETM [§8.2]).
        CHECK(sum->status != scp::Status::kError);
        CHECK(err <= 1e-3);
      }
      CHECK(sum->history.size() >= 1);
      // One symbolic analysis for the whole run, although the subproblem accuracy changes
      // (plus one for the endgame's minimal-change subproblem).
      std::vector<double> levels;
      bool endgame = false;
      for (const auto& h : sum->history) endgame = endgame || h.kind == scp::Finisher::kEndgame;
      for (const auto& h : sum->history) {
        if (!h.is_cetm() && std::find(levels.begin(), levels.end(), h.ipm_tol) == levels.end()) {
          levels.push_back(h.ipm_tol);
        }
      }
      INFO("accuracy levels " << levels.size());
      CHECK(sum->ipm_analyses == 1 + (endgame ? 1 : 0));
      REQUIRE(sum->iterates.size() >= 2);
      // Every SCP iterate inside the bounds (convexity, §7.2); the CETM result too.
      for (const auto& e : sum->iterates) CHECK(violation(d, bounds, e) <= 1e-6);
      // Errors decrease monotonically along the accepted iterates.
      for (size_t k = 1; k < sum->iterates.size(); ++k) {
        CHECK(scp::curvature_error(d.topo, sum->iterates[k], in.target_curvature, in.constrained) <
              scp::curvature_error(d.topo, sum->iterates[k - 1], in.target_curvature,
                                   in.constrained));
      }
    }
  }
}

TEST_CASE("scp.v1_matches_known_optimum_trend") {
  // V1 on the disk: max √τ > 1 (a bump cannot be flattened isometrically) and the finisher
  // raises the final distortion only slightly versus pure SCP [§9.3].
  Disk d;
  scp::Settings with, without;
  without.use_cetm = false;
  without.use_least_change = false;
  without.max_iterations = 10;
  auto a = scp::minimize(d.input(Variant::kV1), with);
  auto b = scp::minimize(d.input(Variant::kV1), without);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(a->status == scp::Status::kFlat);
  CHECK((a->finisher == scp::Finisher::kCetm || a->finisher == scp::Finisher::kLeastChange));
  REQUIRE(b->final_curvature_error < 1e-3);
  CHECK(a->final_energy > 1.01);
  CHECK(std::abs(a->final_energy / b->final_energy - 1.0) < 0.05);
}

TEST_CASE("scp.already_flat_returns_input") {
  // Planar disk, interior flat: nothing to do, e is returned bit-identical.
  mesh::Mesh m = testing::bumpy_disk(3, 0.0);
  const mesh::Topology topo = *mesh::build_topology(m);
  variants::BuilderInput in;
  in.topology = &topo;
  in.e0 = testing::squared_lengths(topo, m);
  testing::flat_interior_targets(topo, &in.target_curvature, &in.constrained);
  in.bounds = *variants::effective_bounds(Variant::kV1, {}, topo.num_faces);
  const Eigen::VectorXd e0 = in.e0;
  auto sum = scp::minimize(in, {});
  REQUIRE(sum);
  CHECK(sum->status == scp::Status::kFlat);
  CHECK(sum->iterations == 0);
  CHECK((sum->e - e0).norm() == 0.0);
  CHECK(sum->final_energy == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("scp.stopping_rules_and_validation") {
  Disk d;
  scp::Settings s;
  s.max_iterations = 1;
  s.use_cetm = false;
  s.use_least_change = false;  // it would flatten the disk after the first step
  auto sum = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(sum);
  CHECK(sum->status == scp::Status::kNotFlat);
  CHECK(sum->reason == scp::StopReason::kMaxIterations);
  CHECK(sum->iterations == 1);
  CHECK(sum->final_curvature_error < sum->initial_curvature_error);
  CHECK(std::string(scp::to_string(sum->status)) == "not_flat");

  scp::Settings bad;
  bad.max_halvings = -1;
  auto err = scp::minimize(d.input(Variant::kV1), bad);
  REQUIRE(!err);
  CHECK(err.error().message.find("max_halvings") != std::string::npos);
  bad = {};
  bad.flat_tol_abs = 0.0;
  CHECK(!bad.validate());
}

TEST_CASE("scp.hard_linearized_constraint_option") {
  // Eq. 12 as an equality instead of the soft term: same fixed point, flat at the end.
  Disk d;
  scp::Settings s;
  s.builder.hard_curvature = true;
  auto sum = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kFlat);
  CHECK(sum->history.front().lambda == 0.0);
  scp::Settings soft;
  auto ref = scp::minimize(d.input(Variant::kV1), soft);
  REQUIRE(ref);
  CHECK(sum->final_energy == doctest::Approx(ref->final_energy).epsilon(0.02));
}

TEST_CASE("scp.flat_torus_grid_without_cones") {
  // A flat torus metric (unit-square grid) with every vertex constrained to K0 = 0: already
  // flat, returned unchanged; from the curved 3D embedding SCP + CETM flattens it.
  const int n = 6, m = 5;
  const mesh::Mesh t = testing::torus_grid(n, m);
  const mesh::Topology topo = *mesh::build_topology(t);
  REQUIRE(topo.genus() == 1);
  variants::BuilderInput in;
  in.topology = &topo;
  in.e0 = testing::flat_torus_lengths(topo, n, m);
  REQUIRE(curvature::check_metric(topo, in.e0));
  in.target_curvature = Eigen::VectorXd::Zero(topo.num_vertices);
  in.constrained.assign(static_cast<size_t>(topo.num_vertices), 1);
  in.bounds = *variants::effective_bounds(Variant::kV1, {}, topo.num_faces);
  CHECK(scp::curvature_error(topo, in.e0, in.target_curvature, in.constrained) < 1e-12);
  auto flat = scp::minimize(in, {});
  REQUIRE(flat);
  CHECK(flat->status == scp::Status::kFlat);
  CHECK(flat->iterations == 0);
  CHECK(flat->final_energy == doctest::Approx(1.0).epsilon(1e-12));
  in.e0 = testing::squared_lengths(topo, t);  // the curved ring torus
  auto curved = scp::minimize(in, {});
  REQUIRE(curved);
  INFO(curved->message);
  CHECK(curved->status == scp::Status::kFlat);
  CHECK(curved->iterations >= 1);
  CHECK(curved->final_energy > 1.0);
}

TEST_CASE("scp.cetm_gate") {
  // Gate = min(1°, 5% of the initial error), which from e0 keeps CETM out of iteration 0; with the
  // gate wide open CETM alone flattens e0 (0 SCP iterations) at a higher max τ than SCP+CETM.
  Disk d;
  scp::Settings open;
  open.cetm_threshold = 10.0;
  open.cetm_threshold_rel = 10.0;
  open.cetm_max_energy_growth = 4.0;  // CETM from e0 has E = 1.65 E(e0) here: accepted
  auto a = scp::minimize(d.input(Variant::kV1), open);
  auto b = scp::minimize(d.input(Variant::kV1), {});
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == scp::Status::kFlat);
  CHECK(a->iterations == 0);
  CHECK(a->cetm_accepted);
  CHECK(b->status == scp::Status::kFlat);
  CHECK(b->iterations >= 1);
  CHECK(b->final_energy < a->final_energy);
  scp::Settings bad;
  bad.cetm_threshold_rel = 0.0;
  CHECK(!bad.validate());
  bad = {};
  bad.cetm_max_energy_growth = 0.0;
  CHECK(!bad.validate());
  // The energy guard: CETM's flat metric from e0 has E = 1.65 E(e0) here (accepted at a
  // gate of 4); with a guard of 0.5 every CETM attempt is rejected and SCP goes on.
  CHECK(a->final_energy > a->initial_energy);
  scp::Settings guarded = open;
  guarded.cetm_max_energy_growth = 0.5;
  guarded.max_iterations = 3;
  auto c = scp::minimize(d.input(Variant::kV1), guarded);
  REQUIRE(c);
  CHECK_FALSE(c->cetm_accepted);
  CHECK(c->cetm_attempts >= 1);
  REQUIRE_FALSE(c->history.empty());
  CHECK(c->history.front().is_cetm());
  CHECK(c->history.front().status_text().find("rejected") != std::string::npos);
  CHECK(c->iterations >= 1);  // SCP ran after the rejection
}

TEST_CASE("scp.cetm_when_scp_stalls") {
  // With the relative gate shut (5% -> 1e-9 of the initial error), CETM still runs below 1° once
  // an accepted SCP step is <= cetm_stall_step; stall_step = 1 makes every step count.
  Disk d;
  scp::Settings stall, never;
  stall.use_least_change = never.use_least_change = false;  // CETM's gates alone
  stall.cetm_threshold_rel = never.cetm_threshold_rel = 1e-9;
  stall.max_iterations = never.max_iterations = 5;
  stall.cetm_stall_step = 1.0;
  never.cetm_stall_step = 1e-12;
  auto a = scp::minimize(d.input(Variant::kV1), stall);
  auto b = scp::minimize(d.input(Variant::kV1), never);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == scp::Status::kFlat);
  CHECK(a->cetm_accepted);
  CHECK(a->iterations <= 2);
  CHECK(b->status == scp::Status::kNotFlat);  // SCP alone: not flat in 5 iterations
  CHECK(b->cetm_attempts == 0);
  scp::Settings bad;
  bad.cetm_stall_step = 0.0;
  CHECK(!bad.validate());
}

TEST_CASE("scp.inexact_subproblems") {
  // Loose SOCP solves while the curvature error is large: tol_l = clamp(factor·err, 1e-8,
  // max) rounded up to a power of ten, recorded per iteration and never looser than max; the
  // run still ends flat, and with fewer IPM iterations than exact solves. V2 has σ and K
  // bounds, so loose e* (outside the bounds by ~tol) are pulled back inside: every iterate
  // is checked against the bounds independently (metric::distortion).
  Disk d;
  for (Variant v : {Variant::kV1, Variant::kV2}) {
    const std::string name = variants::to_string(v);
    CAPTURE(name);
    scp::Settings exact, loose;
    exact.builder.variant = loose.builder.variant = v;
    exact.subproblem_tol_max = 1e-8;
    loose.subproblem_tol_max = 1e-3;
    loose.subproblem_tol_factor = 1e-2;
    loose.record_iterates = true;
    const variants::FaceBounds user{variants::kNoUpperBound, 0.0, 1.5 * 1.5};
    auto in = d.input(v, user);
    const auto bounds = in.bounds;
    auto a = scp::minimize(in, exact);
    auto b = scp::minimize(in, loose);
    REQUIRE(a);
    REQUIRE(b);
    INFO(b->message);
    CHECK(a->status == scp::Status::kFlat);
    CHECK(b->status == scp::Status::kFlat);
    double prev_err = b->initial_curvature_error;
    for (const auto& h : b->history) {
      if (h.is_cetm()) continue;
      const double want = std::clamp(1e-2 * prev_err, 1e-8, 1e-3);
      CHECK(h.ipm_tol >= want * (1 - 1e-12));
      CHECK(h.ipm_tol <= 1e-3);
      CHECK(h.ipm_tol < 10.0 * want * (1 + 1e-12));
      prev_err = h.curvature_error;
    }
    for (const auto& h : a->history) CHECK((h.is_cetm() || h.ipm_tol == 1e-8));
    CHECK(b->history.front().ipm_tol == 1e-3);
    CHECK(b->ipm_iterations < a->ipm_iterations);
    for (const auto& e : b->iterates) CHECK(violation(d, bounds, e) <= 1e-6);
    double pulled = 0.0;
    for (const auto& h : b->history) pulled = std::max(pulled, h.pulled_to_bounds);
    MESSAGE(name << ": largest pull of a loose e* into the bounds " << pulled);
    CHECK(pulled < 1e-2);  // a loose solve is only slightly outside
    // Same optimum up to the looser solves (V1: max τ; V2: area-weighted β).
    CHECK(b->final_energy == doctest::Approx(a->final_energy).epsilon(0.02));
  }
  scp::Settings bad;
  bad.subproblem_tol_max = 0.5;
  CHECK(!bad.validate());
  bad = {};
  bad.subproblem_max_iter = -1;
  CHECK(!bad.validate());
}

TEST_CASE("scp.loose_solutions_are_pulled_into_the_bounds") {
  // K <= 1.1 on the bumpy disk: too tight to flatten, the bound is active and a loose (1e-3)
  // SOCP solution lands slightly outside it. It is moved toward c·e0 (strictly inside) until
  // it is inside, so every accepted iterate still satisfies the bounds (checked with
  // metric::distortion); the run stops not flat, never with an error.
  Disk d;
  scp::Settings s;
  s.subproblem_tol_max = 1e-3;
  s.subproblem_tol_factor = 1e-2;
  s.max_iterations = 15;
  s.record_iterates = true;
  auto in = d.input(Variant::kV1, {variants::kNoUpperBound, 0.0, 1.1 * 1.1});
  const auto bounds = in.bounds;
  auto sum = scp::minimize(in, s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kNotFlat);
  double pulled = 0.0;
  for (const auto& h : sum->history) pulled = std::max(pulled, h.pulled_to_bounds);
  CHECK(pulled > 0.0);
  // How far a point is pulled is the geometry's (0.17 here): the bounds below are the
  // invariant; the pulled point lies strictly between e* and c·e0.
  CHECK(pulled < 1.0);
  REQUIRE(sum->iterates.size() >= 2);
  for (const auto& e : sum->iterates) CHECK(violation(d, bounds, e) <= 1e-6);
}

TEST_CASE("scp.iteration_cap_per_subproblem") {
  // An IPM iteration cap per SCP step: capped results with a usable point are directions.
  // (The cap must stay below what the IPM needs on this disk at the loose tolerance: 7 since
  // the IPM runs without equilibration by default, 9 with the corrector before that.)
  // The [CLW16] subproblem (no proximal term): with it the loose solve needs more than 6.
  Disk d;
  scp::Settings s;
  s.builder.proximal_weight = 0.0;
  s.use_least_change = false;  // SCP steps until CETM, so that some are capped
  s.subproblem_max_iter = 6;
  auto sum = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kFlat);
  bool capped = false;
  for (const auto& h : sum->history) {
    if (h.is_cetm()) continue;
    CHECK(h.ipm_iterations <= 6);
    capped = capped || h.ipm_status == ipm::Status::kMaxIterations;
  }
  CHECK(capped);
}

TEST_CASE("scp.ipm_warm_start") {
  // Settings::ipm_warm_start: each SCP step's IPM starts from the previous step's solution
  // (the IPM iteration savings are tested in ipm.warm_start.*). On this disk the run stays
  // flat at nearly the cold run's energy, and the later steps' IPM runs differ from the cold
  // ones (the warm start reaches the solver); the first step is cold in both.
  Disk d;
  scp::Settings s;
  for (double bad : {-0.1, 1.0, double(NAN)}) {
    s.ipm_warm_start = bad;
    CHECK(!s.validate());
  }
  s.ipm_warm_start = 0.0;
  s.use_least_change = false;  // several SCP steps, so that some are warm-started
  auto cold = scp::minimize(d.input(Variant::kV1), s);
  s.ipm_warm_start = 0.99;
  REQUIRE(s.validate());
  auto warm = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(cold);
  REQUIRE(warm);
  CHECK(cold->status == scp::Status::kFlat);
  CHECK(warm->status == scp::Status::kFlat);
  CHECK(warm->final_energy == doctest::Approx(cold->final_energy).epsilon(0.02));
  REQUIRE(cold->history.size() > 2);
  REQUIRE(warm->history.size() > 2);
  CHECK(warm->history[0].ipm_iterations == cold->history[0].ipm_iterations);
  bool differs = false;
  for (size_t k = 1; k < std::min(cold->history.size(), warm->history.size()); ++k) {
    differs = differs || warm->history[k].ipm_iterations != cold->history[k].ipm_iterations;
  }
  CHECK(differs);
}

TEST_CASE("scp.kkt_fallback_on_ipm_failure") {
  // A cap of 2 IPM iterations makes every subproblem unusable (no point near feasibility):
  // without the fallback the run stops on a solver failure, with it the other KKT path solves
  // the step exactly and the run ends flat.
  Disk d;
  scp::Settings s;
  s.subproblem_max_iter = 2;
  s.kkt_fallback = false;
  s.flat_descent = false;  // it would return the conformal flat metric of e0 instead
  auto off = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(off);
  CHECK(off->status == scp::Status::kError);
  CHECK(off->reason == scp::StopReason::kSolverFailure);
  s.kkt_fallback = true;
  auto on = scp::minimize(d.input(Variant::kV1), s);
  REQUIRE(on);
  INFO(on->message);
  CHECK(on->status == scp::Status::kFlat);
  bool fell_back = false;
  for (const auto& h : on->history) {
    fell_back = fell_back || h.status_text().find("(fallback KKT ldl)") != std::string::npos;
  }
  CHECK(fell_back);
}

TEST_CASE("scp.time_limit_reaches_inside_the_socp") {
  // 12800 faces, exact subproblems (tol 1e-8): one SOCP takes seconds (the first loose one
  // of 7200 faces finished in < 0.3 s once the IPM got its balanced start point). With a
  // 0.3 s budget the IPM itself stops (status max_time, its time_limit_s is the remaining
  // budget) instead of finishing the solve and only then noticing the limit. No timing is
  // asserted, only who stopped.
  const mesh::Mesh m = testing::bumpy_disk(80, 0.35);
  const mesh::Topology topo = *mesh::build_topology(m);
  const Eigen::VectorXd e0 = testing::squared_lengths(topo, m);
  scp::Settings s;
  s.time_limit_s = 0.3;
  s.subproblem_tol_max = 1e-8;
  auto sum = scp::minimize(testing::builder_input(topo, e0, Variant::kV1, {}, {1.0, 0.0, 0.0}), s);
  REQUIRE(sum);
  INFO(sum->message);
  CHECK(sum->status == scp::Status::kNotFlat);
  CHECK(sum->reason == scp::StopReason::kTimeLimit);
  REQUIRE(sum->history.size() <= 1);
  if (!sum->history.empty()) CHECK(sum->history.front().ipm_status == ipm::Status::kMaxTime);
}

TEST_CASE("scp.should_stop_ends_the_run_not_flat") {
  // The hook is asked before each SCP iteration and in every IPM iteration. Answering true
  // from the first record on stops the run after that iteration; answering true on the
  // hook's second call stops the first SOCP itself. Either way: not flat, kStopped, and the
  // returned metric is the last accepted iterate (here e0 or e_1).
  const mesh::Mesh m = testing::bumpy_disk(12, 0.35);
  const mesh::Topology topo = *mesh::build_topology(m);
  const Eigen::VectorXd e0 = testing::squared_lengths(topo, m);
  const auto input = testing::builder_input(topo, e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  SUBCASE("after the first iteration") {
    bool seen = false;
    scp::Settings s;
    s.should_stop = [&seen] { return seen; };
    auto sum = scp::minimize(input, s, [&seen](const scp::IterationRecord&) { seen = true; });
    REQUIRE(sum);
    INFO(sum->message);
    CHECK(sum->status == scp::Status::kNotFlat);
    CHECK(sum->reason == scp::StopReason::kStopped);
    CHECK(sum->iterations == 1);
    CHECK(sum->e.size() == e0.size());
  }
  SUBCASE("inside the first SOCP") {
    int calls = 0;
    scp::Settings s;
    s.should_stop = [&calls] { return ++calls >= 2; };
    auto sum = scp::minimize(input, s);
    REQUIRE(sum);
    INFO(sum->message);
    CHECK(sum->status == scp::Status::kNotFlat);
    CHECK(sum->reason == scp::StopReason::kStopped);
    CHECK(sum->message.find("inside SCP iteration 1") != std::string::npos);
    CHECK(sum->e == e0);
  }
}

TEST_CASE("scp.no_progress_without_bounds_blames_the_triangulation") {
  // V1 has no built-in bounds: an interior vertex of the bumpy disk asked for more angle than
  // its triangles can hold (pi per triangle) stops the line search; the message must not
  // blame distortion bounds that do not exist, while a bounded run names them.
  testing::ScpDisk d;
  auto in = d.input(variants::Variant::kV1);
  mesh::Index v = 0;
  while (d.topo.vertex_on_boundary[static_cast<size_t>(v)] != 0) ++v;
  const auto faces = static_cast<double>(mesh::vertex_faces(d.topo, v).size());
  in.target_curvature[v] = 2 * M_PI - (faces + 0.5) * M_PI;
  scp::Settings s;
  s.max_iterations = 100;
  auto r = scp::minimize(in, s);
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->status == scp::Status::kNotFlat);
  CHECK(r->reason == scp::StopReason::kNoProgress);
  CHECK(r->message.find("no distortion bound applies") != std::string::npos);
  CHECK(r->message.find("bounds are likely too tight") == std::string::npos);
}

TEST_CASE("scp.cetm_result_at_its_best_uniform_scale") {
  // A uniform scale keeps a flat metric flat [§7.1], but CETM's gauge (u = 0 on the disk's
  // boundary [SSP08]) fixes its scale arbitrarily: the finisher's metric is scaled to the
  // lowest energy. Checked from scratch: V1's E = max_f max(σa², 1/σb²) from
  // metric::distortion is no lower at 0.99 or 1.01 times the returned metric.
  Disk d;
  scp::Settings open;  // CETM from e0 at once, accepted at any energy
  open.cetm_threshold = open.cetm_threshold_rel = 10.0;
  open.cetm_max_energy_growth = 1e6;
  open.use_least_change = false;
  auto r = scp::minimize(d.input(Variant::kV1), open);
  REQUIRE(r);
  REQUIRE(r->status == scp::Status::kFlat);
  CHECK(r->iterations == 0);
  CHECK(r->finisher == scp::Finisher::kCetm);
  auto v1_energy = [&](const Eigen::VectorXd& e) {
    double worst = 0.0;
    for (mesh::Index f = 0; f < d.topo.num_faces; ++f) {
      const auto dist = metric::distortion(curvature::face_squared_lengths(d.topo, d.e0, f),
                                           curvature::face_squared_lengths(d.topo, e, f));
      REQUIRE(dist.valid);
      worst = std::max({worst, dist.sigma_a_sq, 1.0 / dist.sigma_b_sq});
    }
    return worst;
  };
  const double at = v1_energy(r->e);
  CHECK(at == doctest::Approx(r->final_energy).epsilon(1e-9));
  CHECK(v1_energy(0.99 * r->e) >= at);
  CHECK(v1_energy(1.01 * r->e) >= at);
}
