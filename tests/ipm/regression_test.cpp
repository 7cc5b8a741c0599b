// Regression corpus: subproblems from the field that the solver once failed on
// (tests/data/cbf/regression_*.cbf). Each must now be solved, checked by its residuals.
#include <doctest/doctest.h>

#include <string>

#include "ipm/cbf.h"
#include "ipm/solver.h"

using namespace bdflat;

TEST_CASE("ipm.regression.stall_cap_disk_v1") {
  // Early iterations grow the gap while pres and mu fall; a merit-only stall rule
  // returned kInsufficientProgress at pres 0.35.
  auto problem =
      ipm::read_cbf(std::string(BDFLAT_TEST_DATA_DIR) + "/cbf/regression_stall_cap_disk_v1.cbf");
  REQUIRE(problem.has_value());
  for (const auto method : {ipm::KktMethod::kNormalCholmod, ipm::KktMethod::kQuasidefiniteMumps,
                            ipm::KktMethod::kQuasidefiniteSupernodal}) {
    CAPTURE(ipm::to_string(method));
    ipm::Settings settings;
    settings.kkt_method = method;
    ipm::Solver solver(settings);
    auto result = solver.solve(*problem);
    REQUIRE(result.has_value());
    CHECK(result->status == ipm::Status::kSolved);
    CHECK(result->pcost == doctest::Approx(1.0733208).epsilon(1e-6));
    // Independent residual check on the returned point.
    const ipm::Vector rz = problem->G * result->x + result->s - problem->h;
    CHECK(rz.lpNorm<Eigen::Infinity>() < 1e-6);
  }
}
