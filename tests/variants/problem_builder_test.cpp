// ProblemBuilder: cone rows at e0 (A = 1, η = 0), cone rows at a perturbed metric against
// the chart-free |η| formula, curvature rows against curvature::gaussian_curvature, the
// objective against metric::distortion, and a fixed pattern across linearizations.
#include "variants/problem_builder.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "metric/triangle_metric.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::ConeKind;
using variants::Variant;

namespace {

struct Fixture : testing::BumpyDisk {
  Fixture() : BumpyDisk(0.4) {}

  // V5 reference: a mildly stretched map (A0, η0) on every face.
  variants::BuilderInput input(Variant v, variants::FaceBounds user = {}) const {
    return testing::builder_input(topo, e0, v, user, {1.1, 0.05, -0.02});
  }
  Eigen::VectorXd perturbed(unsigned seed, double amp) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-amp, amp);
    Eigen::VectorXd e = e0;
    for (Eigen::Index k = 0; k < e.size(); ++k) e[k] *= 1.0 + d(rng);
    REQUIRE(curvature::check_metric(topo, e));
    return e;
  }
};

Eigen::VectorXd slack(const ipm::Problem& p, const Eigen::VectorXd& x) { return p.h - p.G * x; }

}  // namespace

TEST_CASE("variants.bounds.tighter_wins") {
  variants::BoundSpec spec;
  spec.global.max_sigma_a_sq = 9.0;   // σa ≤ 3 tighter than V2's 20
  spec.global.min_sigma_b_sq = 1e-4;  // σb ≥ 0.01 looser than V2's 1/20
  spec.per_face.assign(3, variants::FaceBounds{});
  spec.per_face[1].max_k_sq = 4.0;
  auto b = variants::effective_bounds(Variant::kV2, spec, 3);
  REQUIRE(b);
  CHECK((*b)[0].max_sigma_a_sq == 9.0);
  CHECK((*b)[0].min_sigma_b_sq == doctest::Approx(1.0 / 400.0));
  CHECK((*b)[0].max_k_sq == 400.0);
  CHECK((*b)[1].max_k_sq == 4.0);
  CHECK(!variants::default_bounds(Variant::kV1).has_sigma_a());
  spec.per_face[2].min_sigma_b_sq = 16.0;  // σb ≥ 4 > σa ≤ 3: empty
  auto bad = variants::effective_bounds(Variant::kV2, spec, 3);
  REQUIRE(!bad);
  CHECK(bad.error().message.find("face 2") != std::string::npos);
  CHECK(!variants::effective_bounds(Variant::kV1, spec, 4));  // wrong size
  CHECK(variants::parse_variant("V3") == Variant::kV3);
  CHECK(!variants::parse_variant("v6"));
}

TEST_CASE("variants.builder.cone_rows_at_e0") {
  Fixture fx;
  variants::FaceBounds user{4.0, 0.25, 9.0};  // σa ≤ 2, σb ≥ 0.5, K ≤ 3 on top of defaults
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV3, Variant::kV4, Variant::kV5}) {
    CAPTURE(variants::to_string(v));
    auto b = variants::ProblemBuilder::create(fx.input(v, user), {.variant = v});
    REQUIRE(b);
    REQUIRE(b->problem().validate());
    const auto& L = b->layout();
    const Eigen::VectorXd x = b->point_at(fx.e0);
    const Eigen::VectorXd s = slack(b->problem(), x);
    const auto bounds = b->input().bounds;
    int n_bound_cones = 0;
    for (const auto& tag : b->cone_tags()) {
      const Eigen::Vector3d si = s.segment<3>(tag.first_row);
      Eigen::Vector3d want(0, 0, 0);
      const auto fb =
          tag.face >= 0 ? bounds[static_cast<size_t>(tag.face)] : variants::FaceBounds{};
      const double aux = L.face_aux >= 0 && tag.face >= 0 ? 1.0 : 0.0;  // a_f = y_f = b_f = 1
      switch (tag.kind) {
        case ConeKind::kTauUpper:
          want = {x[L.t] - 1.0, 0, 0};
          break;
        case ConeKind::kTauLower:
          want = {1.0 - x[L.y], 0, 0};
          break;
        case ConeKind::kHyperbolic:
          want = tag.face < 0 ? Eigen::Vector3d(x[L.t] + x[L.y], x[L.t] - x[L.y], 2.0)
                              : Eigen::Vector3d(2.0 * aux, 0.0, 2.0);
          break;
        case ConeKind::kEtaUpper:
          want = {x[L.t], 0, 0};
          break;
        case ConeKind::kAuxSigmaA:
          want = {aux - 1.0, 0, 0};
          break;
        case ConeKind::kAuxSigmaB:
          want = {1.0 - aux, 0, 0};
          break;
        case ConeKind::kBoundSigmaA:
          want = {fb.max_sigma_a_sq - 1.0, 0, 0};
          ++n_bound_cones;
          break;
        case ConeKind::kBoundSigmaB:
          want = {1.0 - fb.min_sigma_b_sq, 0, 0};
          ++n_bound_cones;
          break;
        case ConeKind::kBoundK:
          want = {(fb.max_k_sq - 1.0) / (fb.max_k_sq + 1.0), 0, 0};
          ++n_bound_cones;
          break;
      }
      for (int r = 0; r < 3; ++r)
        CHECK(si[r] == doctest::Approx(want[r]).epsilon(1e-12).scale(1.0));
    }
    CHECK(n_bound_cones >= fx.topo.num_faces);  // the user K bound is a cone in every variant
    if (v == Variant::kV1) CHECK(x[L.t] == doctest::Approx(1.0));
  }
}

TEST_CASE("variants.builder.cone_rows_perturbed_match_metric") {
  Fixture fx;
  const Eigen::VectorXd e = fx.perturbed(11, 0.3);
  auto b = variants::ProblemBuilder::create(fx.input(Variant::kV1, {4.0, 0.25, 9.0}), {});
  REQUIRE(b);
  const Eigen::VectorXd x = b->point_at(e);
  const Eigen::VectorXd s = slack(b->problem(), x);
  const double sc = b->scale();
  for (const auto& tag : b->cone_tags()) {
    if (tag.face < 0) continue;
    const auto l0 = curvature::face_squared_lengths(fx.topo, fx.e0, tag.face);
    const auto l1 = curvature::face_squared_lengths(fx.topo, e, tag.face);
    // |η| from the chart-free symmetric formula of §4.3, A from the raw formula.
    const double eta = std::sqrt(std::max(0.0, metric::eta_abs_sq_symmetric(l0, l1)));
    const double T2 = metric::t_squared(l0);
    const double A = ((-l0[0] + l0[1] + l0[2]) * l1[0] + (l0[0] - l0[1] + l0[2]) * l1[1] +
                      (l0[0] + l0[1] - l0[2]) * l1[2]) /
                     T2;
    const Eigen::Vector3d si = s.segment<3>(tag.first_row);
    CHECK(std::hypot(si[1], si[2]) == doctest::Approx(2.0 * eta).epsilon(1e-9).scale(1.0));
    if (tag.kind == ConeKind::kTauUpper)
      CHECK(si[0] == doctest::Approx(x[b->layout().t] - A).epsilon(1e-9));
    if (tag.kind == ConeKind::kBoundSigmaA) CHECK(si[0] == doctest::Approx(4.0 - A).epsilon(1e-9));
    if (tag.kind == ConeKind::kBoundK) CHECK(si[0] == doctest::Approx(A * 0.8).epsilon(1e-9));
  }
  (void)sc;
}

TEST_CASE("variants.builder.curvature_rows_and_pattern") {
  Fixture fx;
  for (bool hard : {false, true}) {
    CAPTURE(hard);
    auto b = variants::ProblemBuilder::create(fx.input(Variant::kV1), {.hard_curvature = hard});
    REQUIRE(b);
    const Eigen::VectorXd e1 = fx.perturbed(3, 0.2), e2 = fx.perturbed(5, 0.2);
    auto lin1 = b->linearize(e1);
    REQUIRE(lin1);
    const ipm::Problem p1 = b->problem();
    auto lin2 = b->linearize(e2);
    REQUIRE(lin2);
    const ipm::Problem& p2 = b->problem();
    CHECK(p1.same_pattern(p2));
    const auto& J1 = hard ? p1.A : p1.G;
    const auto& J2 = hard ? p2.A : p2.G;
    CHECK((Eigen::Map<const Eigen::VectorXd>(J1.valuePtr(), J1.nonZeros()) -
           Eigen::Map<const Eigen::VectorXd>(J2.valuePtr(), J2.nonZeros()))
              .norm() > 1e-6);
    // r = K0 − K(e2) against the curvature module; J e2 = 0 makes the row equal r at x(e2).
    const Eigen::VectorXd K = curvature::gaussian_curvature(fx.topo, e2);
    const Eigen::VectorXd x = b->point_at(e2);
    const auto& in = b->input();
    double rmax = 0;
    int c = 0;
    for (mesh::Index v = 0; v < fx.topo.num_vertices; ++v) {
      if (!in.constrained[static_cast<size_t>(v)]) continue;
      const double r = in.target_curvature[v] - K[v];
      rmax = std::max(rmax, std::abs(r));
      if (hard) {
        CHECK(p2.b[c] == doctest::Approx(r).epsilon(1e-12));
        CHECK((p2.A * x)[c] == doctest::Approx(0.0).scale(1.0).epsilon(1e-10));
      } else {
        const Eigen::VectorXd s = slack(p2, x);  // u = 0
        CHECK(s[2 * c] == doctest::Approx(r).epsilon(1e-10).scale(1.0));
        CHECK(s[2 * c + 1] == doctest::Approx(-r).epsilon(1e-10).scale(1.0));
      }
      ++c;
    }
    CHECK(c == b->num_constrained());
    CHECK(lin2->residual_inf == doctest::Approx(rmax));
    if (!hard) CHECK(lin2->lambda == doctest::Approx(100.0 * b->energy(e2) / rmax));
  }
}

TEST_CASE("variants.builder.objective_equals_energy") {
  Fixture fx;
  const Eigen::VectorXd e = fx.perturbed(17, 0.25);
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV3, Variant::kV4, Variant::kV5}) {
    CAPTURE(variants::to_string(v));
    auto b = variants::ProblemBuilder::create(fx.input(v), {.variant = v});
    REQUIRE(b);
    REQUIRE(b->linearize(e));
    const ipm::Problem& p = b->problem();
    Eigen::VectorXd x = b->point_at(e);
    if (b->layout().u >= 0) x[b->layout().u] = 0.0;
    const Eigen::MatrixXd P = Eigen::MatrixXd(p.P).selfadjointView<Eigen::Upper>();
    const double obj = 0.5 * x.dot(P * x) + p.q.dot(x) + p.objective_offset;
    // Independent energy: per-face distortion from metric::distortion(l0, l1).
    double E = 0, total = 0;
    std::vector<double> area;
    for (mesh::Index f = 0; f < fx.topo.num_faces; ++f) {
      area.push_back(
          std::sqrt(metric::t_squared(curvature::face_squared_lengths(fx.topo, fx.e0, f))));
      total += area.back();
    }
    for (mesh::Index f = 0; f < fx.topo.num_faces; ++f) {
      const auto d = metric::distortion(curvature::face_squared_lengths(fx.topo, fx.e0, f),
                                        curvature::face_squared_lengths(fx.topo, e, f));
      const double w = area[static_cast<size_t>(f)] / total;
      if (v == Variant::kV1) E = std::max(E, d.tau);
      if (v == Variant::kV2) E += w * d.beta;
      if (v == Variant::kV3) E += w * 2 * ((d.A - 1) * (d.A - 1) + 4 * d.eta_abs * d.eta_abs);
      if (v == Variant::kV4) E = std::max(E, d.eta_abs);
      if (v == Variant::kV5) {
        E += w * ((d.A - 1.1) * (d.A - 1.1) +
                  4 * ((d.re - 0.05) * (d.re - 0.05) + (d.im + 0.02) * (d.im + 0.02)));
      }
    }
    CHECK(b->energy(e) == doctest::Approx(E).epsilon(1e-10));
    CHECK(obj == doctest::Approx(E).epsilon(1e-9));
  }
}

TEST_CASE("variants.builder.rejects_bad_input") {
  Fixture fx;
  auto in = fx.input(Variant::kV1);
  in.e0[3] = -1.0;
  auto b = variants::ProblemBuilder::create(in, {});
  REQUIRE(!b);
  CHECK(b.error().message.find("e0") != std::string::npos);
  auto in5 = fx.input(Variant::kV1);
  CHECK(!variants::ProblemBuilder::create(in5, {.variant = Variant::kV5}));  // no reference
  auto in2 = fx.input(Variant::kV1);
  in2.constrained.pop_back();
  CHECK(!variants::ProblemBuilder::create(in2, {}));
}
