// Ruiz equilibration (ipm/equilibration.h), now off by default: the scaled data against
// E G D, c D q, E h recomputed here, E constant on every SOC block, row and column infinity
// norms pulled toward 1; and the solver with equilibration on and off on a badly scaled
// random SOCP (rows and columns scaled by 1e-3 ... 1e3): both optima pass the KKT check on
// the original data and agree.
#include "ipm/equilibration.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "ipm/solver.h"
#include "ipm_test_util.h"

namespace bdflat::ipm {
namespace {

// Rows of each cone block (uniform within an SOC) and columns scaled by 10^[-3, 3].
Problem badly_scaled(std::mt19937& rng) {
  Problem p = test::random_socp(10, 4, {3, 4, 3}, 0, false, 0.4, rng);
  std::uniform_real_distribution<double> lg(-3.0, 3.0);
  Eigen::VectorXd r(p.G.rows()), c(p.G.cols());
  for (int i = 0; i < p.cones.nonneg; ++i) r[i] = std::pow(10.0, lg(rng));
  int o = p.cones.nonneg;
  for (int d : p.cones.soc) {
    r.segment(o, d).setConstant(std::pow(10.0, lg(rng)));
    o += d;
  }
  for (Eigen::Index j = 0; j < c.size(); ++j) c[j] = std::pow(10.0, lg(rng));
  const Eigen::MatrixXd G = r.asDiagonal() * Eigen::MatrixXd(p.G) * c.asDiagonal();
  return test::make_problem(Eigen::MatrixXd(), c.cwiseProduct(p.q), G, r.cwiseProduct(p.h),
                            p.cones);
}

double max_abs(const Eigen::MatrixXd& M) { return M.cwiseAbs().maxCoeff(); }

TEST_CASE("ipm.equilibration.scalings") {
  std::mt19937 rng(31);
  const Problem p = badly_scaled(rng);
  const ConeSet K(p.cones);
  Problem out;
  const Equilibration eq = equilibrate(p, K, 10, 1e-4, 1e4, out);
  const Eigen::MatrixXd G = Eigen::MatrixXd(p.G), Gt = Eigen::MatrixXd(out.G);
  const Eigen::MatrixXd expect = eq.E.asDiagonal() * G * eq.D.asDiagonal();
  CHECK(max_abs(Gt - expect) <= 1e-12 * max_abs(expect));
  CHECK((out.q - eq.c * eq.D.cwiseProduct(p.q)).norm() <= 1e-12 * (1 + out.q.norm()));
  CHECK((out.h - eq.E.cwiseProduct(p.h)).norm() <= 1e-12 * (1 + out.h.norm()));
  for (int32_t k = 0; k < K.num_soc(); ++k) {
    const auto blk = eq.E.segment(K.soc_offset(k), K.soc_dim(k));
    CHECK(blk.maxCoeff() == blk.minCoeff());  // the cone is preserved
  }
  // The scaled matrix is much better balanced than the input: row and column inf-norms.
  auto spread = [](const Eigen::MatrixXd& M) {
    const Eigen::VectorXd rn = M.cwiseAbs().rowwise().maxCoeff();
    const Eigen::VectorXd cn = M.cwiseAbs().colwise().maxCoeff().transpose();
    return std::max(rn.maxCoeff() / rn.minCoeff(), cn.maxCoeff() / cn.minCoeff());
  };
  CHECK(spread(G) > 1e3);
  CHECK(spread(Gt) < 1e-2 * spread(G));
}

TEST_CASE("ipm.equilibration.on_and_off_agree_on_badly_scaled_data") {
  for (unsigned seed = 40; seed < 44; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    const Problem p = badly_scaled(rng);
    double pcost[2] = {0, 0};
    for (int passes : {0, 10}) {
      INFO("equilibrate_passes " << passes);
      Settings s;
      s.equilibrate_passes = passes;
      Solver solver(s);
      auto r = solver.solve(p);
      REQUIRE(r.has_value());
      REQUIRE(r->status == Status::kSolved);
      const auto k = test::check_kkt(p, *r);
      const double scale =
          1.0 + std::max({p.h.lpNorm<Eigen::Infinity>(), p.q.lpNorm<Eigen::Infinity>(),
                          r->x.lpNorm<Eigen::Infinity>(), r->z.lpNorm<Eigen::Infinity>()});
      CHECK(k.pres <= 1e-7 * scale);
      CHECK(k.dres <= 1e-7 * scale);
      CHECK(k.cone_s <= 1e-12 * scale);
      CHECK(k.cone_z <= 1e-12 * scale);
      CHECK(k.gap <= 1e-6 * (1.0 + std::abs(k.pcost)));
      pcost[passes == 0 ? 0 : 1] = k.pcost;
    }
    CHECK(pcost[0] == doctest::Approx(pcost[1]).epsilon(1e-6));
  }
}

}  // namespace
}  // namespace bdflat::ipm
