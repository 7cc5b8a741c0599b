// ProblemBuilder::model_error (the linear curvature model of [CLW16 §7.1, Eq. 13]) against
// the true curvature (curvature::gaussian_curvature).
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "curvature/curvature.h"
#include "variants/problem_builder.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using variants::Variant;

namespace {

struct Disk : testing::BumpyDisk {
  Disk() : BumpyDisk(0.4) {}
  variants::BuilderInput input() const {
    return testing::builder_input(topo, e0, Variant::kV1, {}, {1.0, 0.0, 0.0});
  }
  Eigen::VectorXd direction(unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    Eigen::VectorXd v(e0.size());
    for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = e0[k] * d(rng);
    return v;
  }
  double true_error(const variants::ProblemBuilder& b, const Eigen::VectorXd& e) const {
    const Eigen::VectorXd K = curvature::gaussian_curvature(topo, e);
    double err = 0;
    for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
      if (b.input().constrained[static_cast<size_t>(v)]) {
        err = std::max(err, std::abs(K[v] - b.input().target_curvature[v]));
      }
    }
    return err;
  }
};

}  // namespace

TEST_CASE("variants.builder.model_error_is_first_order_accurate") {
  Disk d;
  auto b = variants::ProblemBuilder::create(d.input(), {});
  REQUIRE(b);
  CHECK(std::isnan(b->model_error(d.e0)));  // no linearization yet
  auto lin = b->linearize(d.e0);
  REQUIRE(lin);
  REQUIRE(lin->residual_inf > 1e-3);
  CHECK(b->model_error(d.e0) == doctest::Approx(lin->residual_inf).epsilon(1e-12));
  CHECK(b->model_error(2.5 * d.e0) == doctest::Approx(lin->residual_inf).epsilon(1e-9));  // J e = 0
  // |model − truth| = O(t²) along e0 + t·v: halving t divides the gap by ~4.
  const Eigen::VectorXd v = d.direction(11);
  double prev = 0;
  for (double t : {0.02, 0.01, 0.005}) {
    const Eigen::VectorXd e = d.e0 + t * v;
    const double gap = std::abs(b->model_error(e) - d.true_error(*b, e));
    if (prev > 0) CHECK(gap < 0.35 * prev);
    prev = gap;
  }
  CHECK(std::isnan(b->model_error(Eigen::VectorXd::Ones(3))));
}
