// ipm::Settings::validate names the bad field; ipm::Status round-trips through
// to_string / parse_status.
#include <doctest/doctest.h>

#include <string>

#include "ipm/settings.h"
#include "ipm/status.h"

namespace bdflat::ipm {
namespace {

TEST_CASE("ipm.settings.validate") {
  CHECK(Settings{}.validate().has_value());
  Settings s;
  s.tol_feas = 0.0;
  auto st = s.validate();
  REQUIRE_FALSE(st.has_value());
  CHECK(st.error().message.find("tol_feas") != std::string::npos);
  Settings t;
  t.max_iter = 0;
  REQUIRE_FALSE(t.validate().has_value());
  CHECK(t.validate().error().message.find("max_iter") != std::string::npos);
  Settings u;
  u.equilibrate_min = 2.0;
  REQUIRE_FALSE(u.validate().has_value());
}

TEST_CASE("ipm.status.round_trip") {
  for (Status s : {Status::kSolved, Status::kAlmostSolved, Status::kPrimalInfeasible,
                   Status::kDualInfeasible, Status::kMaxIterations, Status::kMaxTime,
                   Status::kNumericalError, Status::kInsufficientProgress}) {
    const auto p = parse_status(to_string(s));
    REQUIRE(p.has_value());
    CHECK(*p == s);
  }
  CHECK(parse_status("kAlmostSolved") == Status::kAlmostSolved);
  CHECK(parse_status("PRIMAL_INFEASIBLE") == Status::kPrimalInfeasible);
  CHECK_FALSE(parse_status("optimal").has_value());
}

TEST_CASE("ipm.settings.kkt_method_round_trip") {
  for (KktMethod m : {KktMethod::kAuto, KktMethod::kNormalCholmod, KktMethod::kQuasidefiniteMumps,
                      KktMethod::kQuasidefiniteSupernodal}) {
    const auto p = parse_kkt_method(to_string(m));
    REQUIRE(p.has_value());
    CHECK(*p == m);
  }
  CHECK(*parse_kkt_method("quasidefinite") == KktMethod::kQuasidefiniteMumps);
  const auto bad = parse_kkt_method("lu");
  REQUIRE_FALSE(bad.has_value());
  CHECK(bad.error().message.find("lu") != std::string::npos);
}

}  // namespace
}  // namespace bdflat::ipm
