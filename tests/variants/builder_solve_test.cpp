// A tiny subproblem of every variant solved by the IPM: the solution must satisfy every
// bound, checked on the returned e* with metric::distortion (independent of the builder),
// and the auxiliary variables must agree with the distortion they bound.
#include <doctest/doctest.h>

#include <cmath>

#include "ipm/solver.h"
#include "metric/triangle_metric.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

TEST_CASE("variants.solve.tiny_problem_respects_bounds") {
  const mesh::Mesh m = testing::bumpy_disk(3, 0.5);
  const mesh::Topology topo = *mesh::build_topology(m);
  const Eigen::VectorXd e0 = testing::squared_lengths(topo, m);
  const variants::FaceBounds user{1.3 * 1.3, 0.0, 1.4 * 1.4};  // σa ≤ 1.3, K ≤ 1.4
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV3, Variant::kV4, Variant::kV5}) {
    CAPTURE(variants::to_string(v));
    variants::BuilderInput in;
    in.topology = &topo;
    in.e0 = e0;
    testing::flat_interior_targets(topo, &in.target_curvature, &in.constrained);
    variants::BoundSpec spec;
    spec.global = user;
    if (v == Variant::kV4) spec.global.max_sigma_a_sq = variants::kNoUpperBound;  // Cb = 1
    in.bounds = *variants::effective_bounds(v, spec, topo.num_faces);
    if (v == Variant::kV5)
      in.reference.assign(static_cast<size_t>(topo.num_faces), {1.0, 0.1, 0.0});
    auto b = variants::ProblemBuilder::create(in, {.variant = v});
    REQUIRE(b);
    auto lin = b->linearize(e0);
    REQUIRE(lin);
    CHECK(lin->residual_inf > 1e-2);  // the bump is curved
    ipm::Solver solver;
    auto res = solver.solve(b->problem());
    REQUIRE(res);
    INFO(res->message);
    // A usable point (the SCP loop accepts these); full accuracy is the IPM's own test suite.
    CHECK(res->status != ipm::Status::kNumericalError);
    CHECK(res->status != ipm::Status::kPrimalInfeasible);
    CHECK(res->status != ipm::Status::kDualInfeasible);
    const Eigen::VectorXd e = b->edge_lengths(res->x);
    REQUIRE(curvature::check_metric(topo, e));
    double max_tau = 0, max_eta = 0;
    for (mesh::Index f = 0; f < topo.num_faces; ++f) {
      const auto d = metric::distortion(curvature::face_squared_lengths(topo, e0, f),
                                        curvature::face_squared_lengths(topo, e, f));
      const auto& fb = in.bounds[static_cast<size_t>(f)];
      REQUIRE(d.valid);
      if (fb.has_sigma_a()) CHECK(d.sigma_a_sq <= fb.max_sigma_a_sq * (1 + 1e-6));
      if (fb.has_sigma_b()) CHECK(d.sigma_b_sq >= fb.min_sigma_b_sq * (1 - 1e-6));
      if (fb.has_k()) CHECK(d.K * d.K <= fb.max_k_sq * (1 + 1e-6));
      max_tau = std::max(max_tau, d.tau);
      max_eta = std::max(max_eta, d.eta_abs);
    }
    const auto& L = b->layout();
    if (v == Variant::kV1) {
      CHECK(res->x[L.t] == doctest::Approx(max_tau).epsilon(1e-5));  // t = max τ at optimum
      CHECK(res->x[L.t] * res->x[L.y] >= 1.0 - 1e-6);
      CHECK(max_tau > 1.0);  // flattening a bump costs distortion
    }
    if (v == Variant::kV4) CHECK(res->x[L.t] == doctest::Approx(2 * max_eta).epsilon(1e-5));
    // The soft term: u = ‖J e − r‖∞ at the optimum (u is its epigraph).
    const Eigen::VectorXd s = b->problem().h - b->problem().G * res->x;
    double viol = 0;
    for (int32_t c = 0; c < 2 * b->num_constrained(); ++c)
      viol = std::max(viol, res->x[L.u] - s[c]);
    CHECK(std::abs(viol - res->x[L.u]) <= 1e-6);
    // The linearized residual shrinks: ‖J e* − r‖∞ = u < ‖r‖∞.
    CHECK(res->x[L.u] < lin->residual_inf);
  }
}
