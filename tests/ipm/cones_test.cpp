// Cone algebra and NT scaling identities on seeded random interior points:
// W z = W^{-1} s = lambda, W W^{-1} = I, W^2 z = s, lambda o (lambda \ v) = v, and the
// closed-form step to the boundary against bisection.
#include "ipm/cones.h"

#include <doctest/doctest.h>

#include <random>

#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

TEST_CASE("ipm.soc.nt_scaling_identity") {
  const unsigned seed = 12345;
  std::mt19937 rng(seed);
  INFO("seed " << seed);
  const ConeDims dims{3, {3, 2, 5, 3, 7}};
  const ConeSet K(dims);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd s = test::random_interior(dims, rng), z = test::random_interior(dims, rng);
    if (trial % 2) s *= 1e-3;  // very different scales of s and z
    NtScaling W;
    REQUIRE(W.compute(K, s, z));
    Eigen::VectorXd wz, wis, w2z, back;
    W.apply_w(K, z, wz);
    W.apply_winv(K, s, wis);
    W.apply_w2(K, z, w2z);
    CHECK((wz - W.lambda).norm() <= 1e-12 * (1 + W.lambda.norm()));
    CHECK((wis - W.lambda).norm() <= 1e-12 * (1 + W.lambda.norm()));
    CHECK((w2z - s).norm() <= 1e-12 * (1 + s.norm()));
    W.apply_winv(K, wz, back);
    CHECK((back - z).norm() <= 1e-12 * (1 + z.norm()));
    CHECK(K.min_margin(W.lambda) > 0.0);
    Eigen::VectorXd v = Eigen::VectorXd::Random(K.rows()), u, vv;
    K.inverse_product(W.lambda, v, u);
    K.product(W.lambda, u, vv);
    CHECK((vv - v).norm() <= 1e-10 * (1 + v.norm()));
  }
}

TEST_CASE("ipm.soc.max_step_matches_bisection") {
  std::mt19937 rng(7);
  const ConeDims dims{2, {3, 4}};
  const ConeSet K(dims);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd u = test::random_interior(dims, rng);
    Eigen::VectorXd d = Eigen::VectorXd::Random(K.rows()) * 3.0;
    const double a = K.max_step(u, d, 1e6);
    if (a >= 1e6) {
      CHECK(K.min_margin(u + 1e6 * d) >= -1e-6);
      continue;
    }
    CHECK(K.min_margin(u + 0.999999 * a * d) > -1e-12);
    CHECK(test::cone_violation(dims, u + 1.000001 * a * d) > 0.0);
  }
}

}  // namespace
}  // namespace bdflat::ipm
